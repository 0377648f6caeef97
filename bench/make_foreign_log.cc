// Writes a foreign log (tests/support/foreign_log.h: an RK4 of the Fossen
// models that is not fathom's, continuously varying forces sampled at 50 Hz).
//   build/bin/make_foreign_log OUT.csv [--model planar3|fossen6] [--excitation planar|heave|all]
//       [--duration S] [--rate HZ] [--noise SIGMA_LIN] [--seed N] [--current N,E,D]
// Noise: SIGMA_LIN on u v w, SIGMA_LIN / 2 on p q r, SIGMA_LIN / 5 on the attitude.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "support/foreign_log.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_foreign_log OUT.csv [--model planar3|fossen6] [--excitation planar|heave|all] "
                         "[--duration S] [--rate HZ] [--noise SIGMA] [--seed N] [--current N,E,D]\n");
    return 2;
  }
  foreign_log::Options o;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--model") o.model = v == "fossen6" ? foreign_log::Model::kFossen6 : foreign_log::Model::kPlanar3;
    else if (k == "--excitation")
      o.excitation = v == "heave" ? foreign_log::Excitation::kHeave
                     : v == "all" ? foreign_log::Excitation::kAll : foreign_log::Excitation::kPlanar;
    else if (k == "--duration") o.duration = std::atof(v.c_str());
    else if (k == "--rate") o.rate = std::atof(v.c_str());
    else if (k == "--noise") {
      const double s = std::atof(v.c_str());
      o.sigma_lin = s, o.sigma_ang = s / 2, o.sigma_att = s / 5;
    } else if (k == "--seed") o.seed = static_cast<unsigned>(std::atoi(v.c_str()));
    else if (k == "--current") std::sscanf(v.c_str(), "%lf,%lf,%lf", &o.current[0], &o.current[1], &o.current[2]);
    else {
      std::fprintf(stderr, "make_foreign_log: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  if (o.current[0] != 0 || o.current[1] != 0 || o.current[2] != 0) o.model = foreign_log::Model::kFossen6;
  foreign_log::WriteCsv(argv[1], foreign_log::Generate(o));
  return 0;
}
