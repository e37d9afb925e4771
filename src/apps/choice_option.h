#pragma once
// An option whose value is one of a few words, each meaning an enum value. CLI11's CheckedTransformer would
// also take the enum's number ("--distances 2") and print its mapping in --help ("{dimacs->2,...}"); this
// takes the words only and lists them.
#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace nctd::cli {

template <class Enum>
CLI::Option* add_choice(CLI::App& cmd, const std::string& name, Enum& into,
                        std::vector<std::pair<std::string, Enum>> choices, const std::string& help) {
  std::vector<std::string> words;
  for (const auto& c : choices) words.push_back(c.first);
  auto* target = &into;
  return cmd
      .add_option_function<std::string>(
          name,
          [target, choices](const std::string& word) {
            for (const auto& [w, value] : choices)
              if (w == word) *target = value;
          },
          help)
      ->check(CLI::IsMember(words))
      ->type_name("WORD");
}

}  // namespace nctd::cli
