// The names of an enum, in one table, and the one toString and parse made from it.  An
// enum E gets its names from a function enumNames(E) beside its declaration (found by
// argument-dependent lookup):
//
//   enum class Mode { continuous, sampled };
//   constexpr EnumNames<Mode, 2> enumNames(Mode) {
//     return {"mode", {{{Mode::continuous, "continuous"}, {Mode::sampled, "sampled"}}}};
//   }
//
// ("mode" names the field in parse's message).  enumToString(e) is e's name ("?" for a
// value outside the table); enumParse<E>(s) the value named s, or std::invalid_argument
// "mode 'x': expected continuous or sampled"; enumChoices<E>() the names as that message
// lists them; enumNameList<E>() the names.
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace walker {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

template <typename E, std::size_t N>
struct EnumNames {
  const char* what;
  std::array<EnumName<E>, N> names;
};

template <typename E>
const char* enumToString(E e) {
  for (const EnumName<E>& n : enumNames(E{}).names)
    if (n.value == e) return n.name;
  return "?";
}

template <typename E>
std::vector<std::string> enumNameList() {
  std::vector<std::string> out;
  for (const EnumName<E>& n : enumNames(E{}).names) out.emplace_back(n.name);
  return out;
}

/// "a, b or c".
template <typename E>
std::string enumChoices() {
  const std::vector<std::string> names = enumNameList<E>();
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i)
    s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return s;
}

template <typename E>
E enumParse(const std::string& s) {
  for (const EnumName<E>& n : enumNames(E{}).names)
    if (s == n.name) return n.value;
  throw std::invalid_argument(std::string(enumNames(E{}).what) + " '" + s + "': expected " +
                              enumChoices<E>());
}

}  // namespace walker
