// A state laid out in a flat array (a host's plugin_state), declared once: a table of named
// fields, each a member of the struct that holds it in code, with the value reset writes. Save,
// Load and Initial go through the table only, so the layout cannot drift from the declaration.
#ifndef AHC_CORE_BASE_STATE_FIELDS_H_
#define AHC_CORE_BASE_STATE_FIELDS_H_

#include <span>

namespace ahc {

template <typename T>
struct StateField {
  const char* name;
  double T::*member;
  double reset;
  const char* unit;
};

template <typename T>
void SaveFields(std::span<const StateField<T>> fields, const T& s, double* out) {
  for (size_t i = 0; i < fields.size(); ++i) out[i] = s.*fields[i].member;
}

template <typename T>
T LoadFields(std::span<const StateField<T>> fields, const double* in) {
  T s;
  for (size_t i = 0; i < fields.size(); ++i) s.*fields[i].member = in[i];
  return s;
}

template <typename T>
T InitialFields(std::span<const StateField<T>> fields) {
  T s;
  for (const StateField<T>& f : fields) s.*f.member = f.reset;
  return s;
}

}  // namespace ahc

#endif  // AHC_CORE_BASE_STATE_FIELDS_H_
