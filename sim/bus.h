// A per-vehicle (or world) bus of named double arrays. Pointers handed out stay
// valid for the bus's lifetime, so plugins resolve names once at configure time.
#ifndef FATHOM_SIM_BUS_H_
#define FATHOM_SIM_BUS_H_

#include <fathom/state.h>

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

  // Every signal's values (part of a running state). Load writes into the
  // existing arrays, so pointers handed out stay valid; false if the saved
  // bus has other signals or sizes than this one.
  void Save(StateWriter& out) const {
    out(static_cast<uint64_t>(signals_.size()));
    for (const auto& kv : signals_) out(kv.first, *kv.second);
  }
  bool Load(StateReader& in) {
    uint64_t n = 0;
    in(n);
    if (!in.ok() || n != signals_.size()) return false;
    std::string name;
    std::vector<double> values;
    for (auto& kv : signals_) {
      in(name, values);
      if (!in.ok() || name != kv.first || values.size() != kv.second->size()) return false;
      *kv.second = values;  // same size: no reallocation, the data pointer stays
    }
    return true;
  }

 private:
  std::map<std::string, std::unique_ptr<std::vector<double>>> signals_;
};

}  // namespace fathom

#endif  // FATHOM_SIM_BUS_H_
