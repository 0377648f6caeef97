// urdfdom, made strict. urdfdom parses a URDF but reports problems only on
// its console (console_bridge), without the file name, and urdfdom 3 goes on
// after an element it cannot parse: a <collision> with an unknown geometry
// (<capsule>) is dropped, a <visual> with a malformed origin is dropped with
// every later <collision> of its link, an <inertial> with mass="abc" stays,
// half read. A hull silently missing gives wrong buoyancy with exit 0.
// ParseUrdf captures urdfdom's messages instead of letting it print them:
// any error it reports is an error of the file, with the line of the element
// (found by reading each of the link's elements alone with urdfdom) and
// urdfdom's reason; then it compares what urdfdom kept with the elements the
// file has, in case an element is ever dropped without a message. Before
// urdfdom runs, the joints are checked to form a tree (urdfdom refuses a loop
// without a line, and leaks it).
#ifndef FATHOM_SIM_URDF_DOM_H_
#define FATHOM_SIM_URDF_DOM_H_

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <string>

namespace fathom {

// `xml` is the file's text and `doc` the same text parsed by tinyxml2 (for the
// lines). Throws InputError "path:line: <collision> of link 'base_link' could
// not be read (urdfdom: Unknown geometry type 'capsule'); fathom needs every
// <collision>, <visual> and <inertial> of a link", or "path: not a valid URDF
// model (urdfdom: ...)" when urdfdom refuses the whole file.
urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& xml, const tinyxml2::XMLDocument& doc,
                                        const std::string& path);

}  // namespace fathom

#endif  // FATHOM_SIM_URDF_DOM_H_
