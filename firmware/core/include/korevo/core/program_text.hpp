#pragma once
// Program files: versioned text, one S-expression with the paper's names.
//
//   ;; korevo-program 1
//   ; generation: 12          (any number of ';' comment lines: provenance)
//   (ROOT (CoGH (THRESH IMAGE 60)) 0.2)
//
// A state primitive names its register first: (READ 0), (WRITE 1 (CoGH IMAGE)).
// Scalars are decimal numbers, converted to Q16.16 exactly (integer parsing,
// the same on every machine); CONV masks are [..] lists of 9, 25 or 49
// coefficients in sixteenths. docs/program-format.md has the grammar.
#include <cstddef>
#include <string>
#include <string_view>

#include "korevo/core/error.hpp"
#include "korevo/core/fixed.hpp"
#include "korevo/core/program.hpp"

namespace korevo {

// Version 2 adds the state primitives, (READ k) and (WRITE k x); a program
// without them is written as version 1, which every build reads.
inline constexpr int kProgramFormatVersion = 2;  // the newest this build reads
inline constexpr int kProgramFormatStateVersion = 2;
// The version a file holding p is written as.
int program_format_version(const Program& p);
inline constexpr std::size_t kMaxProgramFileBytes = 1 << 20;

// A whole program file: header line, comments, one expression. `source`
// names the text in the error (Error::file).
bool parse_program(std::string_view text, Program& out, Error& err, std::string_view source = {});
// One expression without the header (a line of a program list).
bool parse_expression(std::string_view text, Program& out, Error& err, std::string_view source = {});
// (Program files on disk: korevo/files/core_files.hpp, files::load_program_file.)

// A program list's line that holds no program: empty, or a ';' comment from
// its first character (a line of whitespace is an error).
bool is_list_filler(std::string_view line);

// The expression alone, on one line.
std::string format_expression(const Program& p);
// A whole file: header, then each line of `comments` as a '; ' comment, then
// the expression. parse_program(format_program(p)) gives p back.
std::string format_program(const Program& p, std::string_view comments = {});

// Q16.16 from a decimal literal ("-0.25", "60"), exact and platform-independent.
bool parse_fixed(std::string_view text, Fixed& out);
// The shortest decimal that parse_fixed reads back as v.
std::string format_fixed(Fixed v);

}  // namespace korevo
