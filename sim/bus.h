// A per-vehicle (or world) bus of named double arrays. Pointers handed out stay
// valid for the bus's lifetime, so plugins resolve names once at configure time.
#ifndef FATHOM_SIM_BUS_H_
#define FATHOM_SIM_BUS_H_

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fathom {

class Bus {
 public:
  // Get or create; nullptr if it exists with another size.
  double* Get(const std::string& name, int size) {
    auto it = signals_.find(name);
    if (it == signals_.end()) {
      auto v = std::make_unique<std::vector<double>>(static_cast<size_t>(size), 0.0);
      double* p = v->data();
      signals_.emplace(name, std::move(v));
      return p;
    }
    return static_cast<int>(it->second->size()) == size ? it->second->data() : nullptr;
  }
  int Size(const std::string& name) const {
    auto it = signals_.find(name);
    return it == signals_.end() ? -1 : static_cast<int>(it->second->size());
  }
  std::vector<std::string> Names() const {
    std::vector<std::string> out;
    for (const auto& kv : signals_) out.push_back(kv.first);
    return out;
  }

 private:
  std::map<std::string, std::unique_ptr<std::vector<double>>> signals_;
};

}  // namespace fathom

#endif  // FATHOM_SIM_BUS_H_
