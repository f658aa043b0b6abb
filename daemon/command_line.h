// A small declarative command-line parser: options are declared once and the same declarations
// parse argv and print --help.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace amaius {

// Bad usage: the command prints it with a hint to --help and exits with status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CommandLine {
 public:
  CommandLine(std::string usage, std::string summary);

  // --name (no value).
  CommandLine& Flag(const std::string& name, const std::string& help);
  // --name VALUE; repeatable options collect every value.
  CommandLine& Option(const std::string& name, const std::string& value_name,
                      const std::string& help, bool repeatable = false);
  // Accepted positional arguments: between min and max (a max of -1 is unbounded).
  CommandLine& Positionals(const std::string& name, const std::string& help, int min, int max);

  // Throws UsageError on an unknown option, a missing value or a wrong positional count.
  // "--name=value" and "--name value" are both accepted.
  void Parse(const std::vector<std::string>& args);

  bool Has(const std::string& name) const;
  std::string Get(const std::string& name, const std::string& fallback = "") const;
  std::vector<std::string> GetAll(const std::string& name) const;
  // The value as an integer in [min, max]; throws UsageError otherwise.
  int GetInt(const std::string& name, int fallback, int min, int max) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

  std::string Help() const;

 private:
  struct Spec {
    std::string name;
    std::string value_name;  // empty for flags
    std::string help;
    bool repeatable = false;
  };
  const Spec* Find(const std::string& name) const;

  std::string usage_;
  std::string summary_;
  std::vector<Spec> specs_;
  std::string positional_name_;
  std::string positional_help_;
  int positional_min_ = 0;
  int positional_max_ = 0;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positionals_;
};

}  // namespace amaius
