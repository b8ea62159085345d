#pragma once
// Errors are exceptions with a message a user can act on; only the command-line
// tool turns them into exit codes.
#include <stdexcept>
#include <string>

namespace isph {

/// Base class of every error the library reports.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input: a case file, a --set override or a command-line value.
class InputError : public Error {
 public:
  using Error::Error;
};

/// An output file or directory that cannot be written.
class OutputError : public Error {
 public:
  using Error::Error;
};

/// The run cannot go on: NaN, a pressure solve that keeps failing, a particle lost.
class DivergenceError : public Error {
 public:
  using Error::Error;
};

}  // namespace isph
