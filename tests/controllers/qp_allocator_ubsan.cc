// QpAllocator's move assignment under UBSan (issue 17): built with
// -fsanitize=undefined -fno-sanitize-recover=undefined in every build, so the
// undefined behaviour the sanitizer build found fails this test in the normal
// suite too. A default-constructed allocator (the qp_allocation plugin's
// member) is assigned a configured one, as qp_allocation.cc does; with an
// uninitialised Eigen::LLT inside, the move read its ComputationInfo ("load of
// value 32764, which is not a valid value for type 'ComputationInfo'").
#include <fathom/marine/qp_allocator.h>

#include <cstdio>

int main() {
  fathom::marine::QpAllocator a;
  const Eigen::MatrixXd T = Eigen::MatrixXd::Identity(3, 4);
  const Eigen::VectorXd w = Eigen::VectorXd::Ones(4), q = Eigen::VectorXd::Constant(3, 100.0);
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(4, -10.0), hi = Eigen::VectorXd::Constant(4, 10.0);
  a = fathom::marine::QpAllocator(T, w, q, 0.0, lo, hi);
  fathom::marine::QpAllocator b;
  b = a;  // the copy too
  std::puts("QpAllocator: move and copy assignment are defined behaviour");
  return 0;
}
