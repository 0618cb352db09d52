#pragma once
// Options whose values are the names of an enum's values: CLI11 checks the word against
// the names toString gives and converts it (CLI::CheckedTransformer over them), and the help
// lists them as {a,b,...}.

#include <CLI/CLI.hpp>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace sealdec::cli {

/// Registers `name` on `cmd` for `value`, one of `values`, each named by toString(Enum) (which
/// must be declared beside the enum). The help shows the names and the current value as the
/// default.
template <class Enum>
CLI::Option* addEnumOption(CLI::App& cmd, const std::string& name, Enum& value, std::initializer_list<Enum> values,
                           const std::string& help) {
  std::vector<std::pair<std::string, Enum>> names;
  std::string list;
  for (Enum e : values) {
    names.emplace_back(toString(e), e);
    list += (list.empty() ? "{" : ",") + std::string(toString(e));
  }
  list += "}";
  // Names only (CheckedTransformer would take the enum's numbers too), and a message that
  // lists them; inserted before the transformer, so it runs first.
  auto known = [names, list](std::string& text) {
    for (const auto& entry : names)
      if (entry.first == text) return std::string();
    return "'" + text + "' is not one of " + list;
  };
  return cmd.add_option(name, value, help)
      ->transform(CLI::CheckedTransformer(names).description(list))
      ->transform(CLI::Validator(known, ""))
      ->type_name("TEXT")
      ->default_str(toString(value));
}

}  // namespace sealdec::cli
