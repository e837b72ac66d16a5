#pragma once
#include <stdexcept>
#include <string>

namespace shearlab {

// Bad input from a user: a file, a field, a value outside its range. Library code
// throws it; only main turns it into exit code 2 (DEVELOPERS.md, "Bad input").
class InputError : public std::runtime_error {
 public:
  // source: the file (or "command line"); field: a JSON path or option name, may be empty.
  InputError(std::string source, std::string field, const std::string& message)
      : std::runtime_error(compose(source, field, message)),
        source_(std::move(source)),
        field_(std::move(field)),
        message_(message) {}

  const std::string& source() const { return source_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }
  // The same error located in `source`, for one thrown where the file is not known (deep in
  // a parser, or in the engine); an error that names its file already keeps it.
  InputError in(const std::string& source) const {
    return source_.empty() ? InputError(source, field_, message_) : *this;
  }

 private:
  static std::string compose(const std::string& source, const std::string& field,
                             const std::string& message) {
    std::string s = source;
    if (!field.empty()) s += (s.empty() ? "" : ": ") + field;
    return s.empty() ? message : s + ": " + message;
  }
  std::string source_;
  std::string field_;
  std::string message_;
};

// A failure while doing valid work (I/O error, simulation blow-up): exit code 1.
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A run asked to stop (SIGTERM, SIGINT) that stopped cleanly, its checkpoint written: main
// exits 128 + the signal, as a process the signal ended would, and the same command resumes.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A subcommand whose issue has not landed: it says so instead of pretending (exit 2).
class NotAvailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace shearlab
