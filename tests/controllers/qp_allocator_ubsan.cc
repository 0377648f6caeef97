// QpAllocator's move assignment under UBSan (issue 17): built with
// -fsanitize=undefined -fno-sanitize-recover=undefined in every build, so the
// undefined behaviour the sanitizer build found fails this test in the normal
// suite too. A default-constructed allocator (the qp_allocation plugin's
// member) is assigned a configured one, as qp_allocation.cc does; with an
// uninitialised Eigen::LLT inside, the move read its ComputationInfo ("load of
// value 32764, which is not a valid value for type 'ComputationInfo'").
#include <fathom/marine/qp_allocator.h>

#include <cstdio>
#include <cstring>
#include <new>

using fathom::marine::QpAllocator;

int main() {
  // Default-construct in memory filled with a pattern, so that whatever the
  // constructor leaves uninitialised holds an invalid enum value every time
  // (on the stack it is whatever was there: sometimes valid by chance).
  alignas(QpAllocator) unsigned char buf[2][sizeof(QpAllocator)];
  std::memset(buf, 0xA5, sizeof buf);
  QpAllocator* a = new (buf[0]) QpAllocator;
  QpAllocator* b = new (buf[1]) QpAllocator;
  const Eigen::MatrixXd T = Eigen::MatrixXd::Identity(3, 4);
  const Eigen::VectorXd w = Eigen::VectorXd::Ones(4), q = Eigen::VectorXd::Constant(3, 100.0);
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(4, -10.0), hi = Eigen::VectorXd::Constant(4, 10.0);
  *b = *a;                                     // a copy of a default one
  *a = QpAllocator(T, w, q, 0.0, lo, hi);      // what qp_allocation.cc does: a configured one moved over it
  a->~QpAllocator();
  b->~QpAllocator();
  std::puts("QpAllocator: move and copy assignment are defined behaviour");
  return 0;
}
