#pragma once
#include <string>
#include <type_traits>
#include <vector>

#include "onion/io/checkpoint.hpp"

// Each component lists its checkpoint fields once, in a function template over a visitor
// (`template <class Fields> void checkpoint(Fields& f)`): CheckpointWriter copies each field
// into a checkpoint, CheckpointReader out of one, so saving and restoring cannot disagree.
// Values are stored as doubles (exact for the counts and indices of a run, below 2^53).
namespace onion::sim {

class CheckpointWriter {
 public:
  static constexpr bool reading = false;
  explicit CheckpointWriter(Checkpoint& cp) : cp_(cp) {}

  template <class T>
  void value(const std::string& name, const T& x) {
    cp_.scalars[name] = static_cast<double>(x);
  }
  // A field that checkpoints of earlier versions lack: written as any other.
  template <class T>
  void optional_value(const std::string& name, const T& x) {
    value(name, x);
  }
  template <class T>
  void values(const std::string& name, const std::vector<T>& a) {
    cp_.arrays[name].assign(a.begin(), a.end());
  }

 private:
  Checkpoint& cp_;
};

class CheckpointReader {
 public:
  static constexpr bool reading = true;
  explicit CheckpointReader(const Checkpoint& cp) : cp_(cp) {}

  // Throws InputError naming the file if the field is missing.
  template <class T>
  void value(const std::string& name, T& x) {
    x = from_double<T>(cp_.scalar(name));
  }
  // Leaves x as it is where the checkpoint lacks the field.
  template <class T>
  void optional_value(const std::string& name, T& x) {
    if (const auto it = cp_.scalars.find(name); it != cp_.scalars.end())
      x = from_double<T>(it->second);
  }
  template <class T>
  void values(const std::string& name, std::vector<T>& a) {
    const std::vector<double>& saved = cp_.array(name);
    a.clear();
    a.reserve(saved.size());
    for (const double x : saved) a.push_back(from_double<T>(x));
  }
  [[nodiscard]] bool has_array(const std::string& name) const { return cp_.arrays.contains(name); }
  [[nodiscard]] bool has_value(const std::string& name) const { return cp_.scalars.contains(name); }
  [[nodiscard]] const std::vector<double>& array(const std::string& name) const {
    return cp_.array(name);
  }

 private:
  template <class T>
  static T from_double(double x) {
    if constexpr (std::is_same_v<T, bool>)
      return x != 0.0;
    else if constexpr (std::is_enum_v<T>)
      return static_cast<T>(static_cast<std::underlying_type_t<T>>(x));
    else
      return static_cast<T>(x);
  }

  const Checkpoint& cp_;
};

}  // namespace onion::sim
