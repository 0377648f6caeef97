// libFuzzer target: the world parser. The input is a world file's text; it is
// loaded as if it were <source>/worlds/fuzz.world (so the shipped worlds'
// relative model paths resolve), then compiled into a Model (vehicle models,
// plugin libraries, overlaps) and made into a Simulation (every plugin
// configured). Bad input must end in InputError; anything else is a finding:
// a crash, a sanitizer report, a hang, or another exception (reported as a
// crash by abort()).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_common.h"
#include "sim/simulation.h"
#include "sim/world_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  fathom::fuzz::Guard([&] {
    const fathom::WorldSpec spec = fathom::LoadWorldString(xml, fathom::fuzz::SourcePath("worlds/fuzz.world"));
    fathom::Simulation sim(spec, &fathom::fuzz::Loader());
  });
  return 0;
}
