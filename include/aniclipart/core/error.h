// Errors: one exception hierarchy for the whole library; the CLI maps each kind to an exit code.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace aniclipart {

/// What went wrong, in the terms of the CLI's exit codes.
enum class ErrorKind {
  Usage = 1,     ///< the caller asked for something impossible (bad option value, unknown format)
  BadInput = 2,  ///< an input file is missing, unreadable or malformed; the message names the file
  Internal = 3,  ///< a bug or an unexpected failure of a dependency
};

/// The one exception type thrown at public boundaries.
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }
  int exit_code() const { return static_cast<int>(kind_); }

 private:
  ErrorKind kind_;
};

/// Bad input, always naming the file: "<file>: <what is wrong>".
inline Error input_error(const std::string& file, const std::string& what) {
  return Error(ErrorKind::BadInput, file.empty() ? what : file + ": " + what);
}

/// A usage error (bad option, impossible request).
inline Error usage_error(const std::string& what) { return Error(ErrorKind::Usage, what); }

namespace detail {
inline void append(std::ostringstream&) {}
template <typename T, typename... Rest>
void append(std::ostringstream& os, const T& first, const Rest&... rest) {
  os << first;
  append(os, rest...);
}
}  // namespace detail

/// Concatenates any streamable values into a message.
template <typename... Args>
std::string str_cat(const Args&... args) {
  std::ostringstream os;
  detail::append(os, args...);
  return os.str();
}

}  // namespace aniclipart

/// Precondition check at a public boundary: throws aniclipart::Error(Usage) naming the function.
#define ANICLIPART_CHECK(cond, ...)                                                              \
  do {                                                                                           \
    if (!(cond))                                                                                 \
      throw ::aniclipart::Error(::aniclipart::ErrorKind::Usage,                                  \
                                ::aniclipart::str_cat(__func__, ": ", __VA_ARGS__));             \
  } while (0)
