// Writing identified hydrodynamic coefficients back into a copy of a URDF.
//
// `fathom identify` ends by writing the vehicle's URDF again, with the
// estimated coefficients in its gz-sim Hydrodynamics block, so that the copy
// loads unchanged in fathom (plugins/hydrodynamics) and in Gazebo:
//
//   <gazebo>
//     <!-- comment -->
//     <plugin filename="gz-sim-hydrodynamics-system" name="gz::sim::systems::Hydrodynamics">
//       <link_name>base_link</link_name>
//       <xDotU>-27.08</xDotU>   ...
//
// Values: gz-sim element names and convention (xDotU, xU, xUabsU, nRabsR...;
// base_link FLU, Fossen-negative signs; SI units: kg, kg m, kg m^2 for added
// mass, kg/s, kg m/s, ... for linear, kg/m, ... for quadratic damping). For the
// diagonal coefficients the FLU and FRD numbers are the same. Each number is
// written with the shortest text that reads back to the identical double
// (std::to_chars), e.g. 0.1 + 0.2 as 0.30000000000000004.
//
// The block edited is the first <gazebo><plugin> whose filename contains
// "hydrodynamics" (any case) or whose name is "gz::sim::systems::Hydrodynamics".
// A coefficient already there has its text replaced where it is; a missing one
// is appended at the end of the plugin (added mass, linear, quadratic, in
// gz-sim's index order). When the URDF has no such block, one is appended to
// <robot> with <link_name> = the root link. The text `comment` is put as one XML
// comment immediately before the <plugin> element ("--" in it becomes "- -",
// which XML comments cannot contain).
//
// Everything else is kept byte for byte (whitespace, comments, other <gazebo>
// blocks), so `diff src dst` shows just the coefficients, the comment and the
// mesh paths. Relative mesh paths (<mesh filename="meshes/hull.stl"/> or any
// filename without a scheme) are rewritten relative to dst's folder so that
// they still name the same file, resolved as sim/vehicle_model.cc does
// (relative to the URDF's folder); absolute paths, package:// and file:// URIs
// (any "scheme://") are left as they are.
//
// dst is written atomically: dst + ".tmp", then renamed over dst. Its folder
// must exist.
//
// Errors: fathom::InputError (sim/error.h) with the file and line for a src
// that cannot be read, malformed XML, no <robot> root, a Hydrodynamics block
// with the same element twice for a key of `values`, a URDF without a root
// link when a block has to be created, dst being src (same canonical path or
// same file), or dst not writable. std::invalid_argument for a key that is not
// an XML element name or a value that is not finite. On any error dst is left
// untouched.
#ifndef FATHOM_SYSID_URDF_WRITEBACK_H_
#define FATHOM_SYSID_URDF_WRITEBACK_H_

#include <map>
#include <string>

namespace fathom::sysid {

void WriteIdentifiedUrdf(const std::string& src_urdf, const std::string& dst_urdf,
                         const std::map<std::string, double>& values, const std::string& comment);

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_URDF_WRITEBACK_H_
