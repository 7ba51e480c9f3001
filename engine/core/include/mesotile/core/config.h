// Reading TOML config files (materials, scenes) with the error policy of error.h: every error
// names the file, the line and the key, and says what was expected; a key nobody asked for is an
// error (ConfigUnknownKey), so a typo is never silently ignored. Include only from parser .cpp
// files: toml++ costs about a second per translation unit.
#pragma once

#include <mesotile/core/error.h>
#include <mesotile/core/file.h>

#include <toml++/toml.h>

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace mesotile {

// Parses a TOML document; syntax errors become Error(ParseError) with file and line.
toml::table parse_config(std::string_view text, const fs::path& file);

class ConfigReader {
 public:
  // `prefix` names this table in messages ("objects[2]"); empty at the top level.
  ConfigReader(const toml::table& table, fs::path file, std::string prefix = {});

  // The node of `key` ("key" or "section.key"), or null; marks the key as known.
  const toml::node* node(const std::string& key);
  double number(const std::string& key, double fallback, double lo, double hi, bool lo_open = false);
  int integer(const std::string& key, int fallback, int lo, int hi);
  bool boolean(const std::string& key, bool fallback);
  std::optional<std::string> string(const std::string& key);
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& choices);
  // An array of exactly `count` numbers, each in [lo, hi].
  std::optional<std::vector<double>> numbers(const std::string& key, std::size_t count, double lo, double hi);
  // A path relative to the config file's folder; when `must_exist`, a missing file is FileNotFound.
  std::optional<fs::path> path(const std::string& key, bool must_exist = true);
  // The tables of an array of tables ([[key]]), each with its own reader (prefix "key[i]").
  std::vector<ConfigReader> tables(const std::string& key);
  // A sub-table ([key]) with its own reader, or none.
  std::optional<ConfigReader> table(const std::string& key);
  // A table of string values ({ name = "value", ... }): the key = value pairs, in file order.
  std::vector<std::pair<std::string, std::string>> string_map(const std::string& key);

  [[noreturn]] void missing(const std::string& key, const std::string& what) const;
  [[noreturn]] void fail(ErrorId id, const std::string& key, const std::string& message, const std::string& expected) const;
  // Rejects every key of this table (and of sub-tables read through table() / tables()) that
  // nobody asked for.
  void reject_unknown() const;

  int line(const std::string& key) const;  // 0 when the key is absent
  int line() const;                        // the table's own line
  const fs::path& file() const { return file_; }
  std::string full(const std::string& key) const;

 private:
  const toml::table* table_;
  fs::path file_;
  std::string prefix_;
  // Shared by copies of a reader, so that what a copy reads counts for the original.
  std::shared_ptr<std::set<std::string>> known_;
  std::shared_ptr<std::vector<ConfigReader>> children_;  // readers handed out, checked by reject_unknown
};

}  // namespace mesotile
