#include <mesotile/core/config.h>

#include <sstream>

namespace mesotile {
namespace {

template <typename... Args>
std::string cat(const Args&... args) {
  std::ostringstream out;  // not string operator+: g++ 12 reports a false -Wrestrict on chains of it
  (out << ... << args);
  return out.str();
}

int line_of(const toml::node& n) { return int(n.source().begin.line); }

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

toml::table parse_config(std::string_view text, const fs::path& file) {
  try {
    return toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw Error(ErrorId::ParseError, file.string(), int(e.source().begin.line), std::string(e.description()),
                "a TOML file (https://toml.io)");
  }
}

ConfigReader::ConfigReader(const toml::table& table, fs::path file, std::string prefix)
    : table_(&table), file_(std::move(file)), prefix_(std::move(prefix)), known_(std::make_shared<std::set<std::string>>()), children_(std::make_shared<std::vector<ConfigReader>>()) {}

std::string ConfigReader::full(const std::string& key) const { return prefix_.empty() ? key : cat(prefix_, '.', key); }

const toml::node* ConfigReader::node(const std::string& key) {
  known_->insert(key);
  const auto dot = key.find('.');
  const toml::table* table = table_;
  std::string leaf = key;
  if (dot != std::string::npos) {
    const std::string section = key.substr(0, dot);
    known_->insert(section);
    const toml::node* s = table_->get(section);
    if (!s) return nullptr;
    if (!s->is_table()) fail(ErrorId::ConfigType, section, cat(full(section), " is ", type_name(*s)), cat("a table [", full(section), "]"));
    table = s->as_table();
    leaf = key.substr(dot + 1);
  }
  return table->get(leaf);
}

void ConfigReader::fail(ErrorId id, const std::string& key, const std::string& message, const std::string& expected) const {
  const int l = line(key);
  throw Error(id, file_.string(), l ? l : line(), message, expected);
}

int ConfigReader::line(const std::string& key) const {
  const auto dot = key.find('.');
  const toml::node* n = nullptr;
  if (dot == std::string::npos) {
    n = table_->get(key);
  } else if (const toml::node* s = table_->get(key.substr(0, dot)); s && s->is_table()) {
    n = s->as_table()->get(key.substr(dot + 1));
  }
  return n ? line_of(*n) : 0;
}

int ConfigReader::line() const { return std::max(1, line_of(*table_)); }

double ConfigReader::number(const std::string& key, double fallback, double lo, double hi, bool lo_open) {
  const toml::node* n = node(key);
  if (!n) return fallback;
  if (!n->is_number()) fail(ErrorId::ConfigType, key, cat(full(key), " is ", type_name(*n)), "a number");
  const double v = n->is_integer() ? double(*n->value<std::int64_t>()) : *n->value<double>();
  if (!(lo_open ? v > lo : v >= lo) || !(v <= hi))
    fail(ErrorId::ConfigRange, key, cat(full(key), " = ", number_text(v), " is out of range"),
         cat(lo_open ? "(" : "[", number_text(lo), ", ", number_text(hi), "]"));
  return v;
}

int ConfigReader::integer(const std::string& key, int fallback, int lo, int hi) {
  const toml::node* n = node(key);
  if (!n) return fallback;
  if (!n->is_integer()) fail(ErrorId::ConfigType, key, cat(full(key), " is ", type_name(*n)), "an integer");
  const std::int64_t v = *n->value<std::int64_t>();
  if (v < lo || v > hi) fail(ErrorId::ConfigRange, key, cat(full(key), " = ", v, " is out of range"), cat("an integer in [", lo, ", ", hi, "]"));
  return int(v);
}

bool ConfigReader::boolean(const std::string& key, bool fallback) {
  const toml::node* n = node(key);
  if (!n) return fallback;
  if (!n->is_boolean()) fail(ErrorId::ConfigType, key, cat(full(key), " is ", type_name(*n)), "true or false");
  return *n->value<bool>();
}

std::optional<std::string> ConfigReader::string(const std::string& key) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  if (!n->is_string()) fail(ErrorId::ConfigType, key, cat(full(key), " is ", type_name(*n)), "a string");
  return *n->value<std::string>();
}

std::string ConfigReader::choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& choices) {
  const auto v = string(key);
  if (!v) return fallback;
  for (const auto& c : choices)
    if (*v == c) return c;
  std::ostringstream allowed;
  allowed << "one of";
  for (const auto& c : choices) allowed << " \"" << c << '"';
  fail(ErrorId::ConfigRange, key, cat(full(key), " = \"", *v, "\" is not allowed"), allowed.str());
}

std::optional<std::vector<double>> ConfigReader::numbers(const std::string& key, std::size_t count, double lo, double hi) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  const std::string expected = cat("an array of ", count, " numbers in [", number_text(lo), ", ", number_text(hi), "]");
  if (!n->is_array() || n->as_array()->size() != count) fail(ErrorId::ConfigType, key, cat(full(key), " is ", type_name(*n)), expected);
  std::vector<double> values;
  for (const auto& element : *n->as_array()) {
    if (!element.is_number()) fail(ErrorId::ConfigType, key, cat(full(key), " holds ", type_name(element)), expected);
    const double v = element.is_integer() ? double(*element.value<std::int64_t>()) : *element.value<double>();
    if (!(v >= lo && v <= hi))  // written so that NaN is out of range too
      fail(ErrorId::ConfigRange, key, cat(full(key), " holds ", number_text(v), ", out of range"), expected);
    values.push_back(v);
  }
  return values;
}

std::optional<fs::path> ConfigReader::path(const std::string& key, bool must_exist) {
  const auto v = string(key);
  if (!v) return std::nullopt;
  const fs::path resolved = (file_.parent_path() / *v).lexically_normal();
  std::error_code ec;
  if (must_exist && !fs::is_regular_file(resolved, ec))
    fail(ErrorId::FileNotFound, key, cat(full(key), " names \"", *v, "\", which does not exist (looked for ", resolved.string(), ")"),
         cat("a path relative to ", file_.filename().string()));
  return resolved;
}

std::vector<ConfigReader> ConfigReader::tables(const std::string& key) {
  std::vector<ConfigReader> out;
  const toml::node* n = node(key);
  if (!n) return out;
  if (!n->is_array_of_tables()) fail(ErrorId::ConfigType, key, cat(full(key), " is ", type_name(*n)), cat("tables [[", full(key), "]]"));
  std::size_t i = 0;
  for (const auto& element : *n->as_array()) {
    out.emplace_back(*element.as_table(), file_, cat(full(key), '[', i++, ']'));
    children_->push_back(out.back());
  }
  return out;
}

std::optional<ConfigReader> ConfigReader::table(const std::string& key) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  if (!n->is_table()) fail(ErrorId::ConfigType, key, cat(full(key), " is ", type_name(*n)), cat("a table [", full(key), "]"));
  ConfigReader reader(*n->as_table(), file_, full(key));
  children_->push_back(reader);
  return reader;
}

std::vector<std::pair<std::string, std::string>> ConfigReader::string_map(const std::string& key) {
  std::vector<std::pair<std::string, std::string>> out;
  const toml::node* n = node(key);
  known_->insert(key + ".*");  // its keys are names, not options
  if (!n) return out;
  if (!n->is_table()) fail(ErrorId::ConfigType, key, cat(full(key), " is ", type_name(*n)), "a table of name = \"value\" pairs");
  for (auto&& [k, v] : *n->as_table()) {
    if (!v.is_string())
      throw Error(ErrorId::ConfigType, file_.string(), line_of(v), cat(full(key), '.', k.str(), " is ", type_name(v)), "a string");
    out.emplace_back(std::string(k.str()), *v.value<std::string>());
  }
  return out;
}

void ConfigReader::missing(const std::string& key, const std::string& what) const {
  // "section.key": at the [section] line when the section is there, and say where the key goes.
  if (const auto dot = key.find('.'); dot != std::string::npos) {
    const std::string section = key.substr(0, dot);
    const int l = line(section);
    throw Error(ErrorId::ConfigMissingKey, file_.string(), l ? l : line(), cat(full(key), " is required: ", what),
                cat("[", full(section), "] with ", key.substr(dot + 1), " = ..."));
  }
  throw Error(ErrorId::ConfigMissingKey, file_.string(), line(), cat(full(key), " is required: ", what), cat(key, " = ..."));
}

void ConfigReader::reject_unknown() const {
  for (auto&& [k, v] : *table_) {
    const std::string key(k.str());
    bool known = known_->count(key) > 0;
    if (known && v.is_table()) {  // a [section] read through dotted keys: check its keys too
      for (auto&& [sk, sv] : *v.as_table()) {
        (void)sv;
        if (!known_->count(cat(key, '.', sk.str())) && !known_->count(key + ".*")) {
          bool child = false;
          for (const auto& c : *children_) child = child || c.prefix_ == full(key);
          if (!child) {
            std::ostringstream expected;
            expected << "one of";
            for (const auto& kk : *known_)
              if (kk.rfind(key + ".", 0) == 0) expected << ' ' << kk;
            throw Error(ErrorId::ConfigUnknownKey, file_.string(), int(sk.source().begin.line),
                        cat("unknown key ", full(key), '.', sk.str()), expected.str());
          }
        }
      }
    }
    if (!known) {
      std::ostringstream expected;
      expected << "one of";
      for (const auto& kk : *known_)
        if (kk.find('.') == std::string::npos) expected << ' ' << kk;
      throw Error(ErrorId::ConfigUnknownKey, file_.string(), int(k.source().begin.line), cat("unknown key ", full(key)), expected.str());
    }
  }
  for (const auto& c : *children_) c.reject_unknown();
}

}  // namespace mesotile
