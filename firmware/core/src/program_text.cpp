#include "korevo/core/program_text.hpp"
#include "korevo/core/text_excerpt.hpp"

#include <cstdio>
#include <cstring>

namespace korevo {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}
bool is_number_start(char c) { return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.'; }

bool same_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'a' && x <= 'z') x = static_cast<char>(x - 32);
    if (y >= 'a' && y <= 'z') y = static_cast<char>(y - 32);
    if (x != y) return false;
  }
  return true;
}

class Parser {
 public:
  Parser(std::string_view text, Program& out, Error& err) : s_(text), p_(out), err_(err) {}

  bool header() {
    if (s_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // the byte-order mark some editors put first
    skip_blank_lines();
    const std::string_view magic = ";; korevo-program";
    const std::string expected =
        "';; korevo-program N' (N from 1 to " + std::to_string(kProgramFormatVersion) + ", this build's formats)";
    if (pos_ >= s_.size()) return fail("an empty file, not a korevo program: the first line must be " + expected);
    if (s_.substr(pos_, magic.size()) != magic) return fail("not a korevo program: the first line must be " + expected);
    pos_ += magic.size();
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;
    std::size_t start = pos_;
    int version = 0;
    while (pos_ < s_.size() && s_[pos_] >= '0' && s_[pos_] <= '9' && pos_ - start < 6)
      version = version * 10 + (s_[pos_++] - '0');
    if (pos_ == start || s_[start - 1] != ' ') return fail("the header must read " + expected);
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;  // trailing blanks are no text
    if (pos_ < s_.size() && s_[pos_] != '\n' && s_[pos_] != '\r')
      return fail("unexpected text after the header's version");
    if (version < 1 || version > kProgramFormatVersion) {
      pos_ = start;
      return fail("unsupported program format version " + std::to_string(version) + " (this build reads 1 to " +
                  std::to_string(kProgramFormatVersion) + ")");
    }
    version_ = version;
    return true;
  }

  bool expression() {
    p_.count = 0;
    p_.mask_count = 0;
    skip_space_and_comments();
    if (pos_ >= s_.size()) return fail("no program expression");
    Type t;
    if (!node(1, t)) return false;
    skip_space_and_comments();
    if (pos_ < s_.size()) return fail("unexpected text after the program's expression");
    if (p_.op(0) != Op::ROOT) return fail_at(node_pos_[0], "the program must be a ROOT expression");
    const ProgramCheck check = check_program(p_);
    if (!check.ok) return fail_at(check.node >= 0 ? node_pos_[check.node] : node_pos_[0], check.reason);
    return true;
  }

 private:
  bool fail(const std::string& message) { return fail_at(pos_, message); }
  bool fail_at(std::size_t at, const std::string& message) {
    err_.line = 1;
    err_.column = 1;
    for (std::size_t i = 0; i < at && i < s_.size(); ++i) {
      if (s_[i] == '\n') {
        ++err_.line;
        err_.column = 1;
      } else {
        ++err_.column;
      }
    }
    err_.message = message;
    return false;
  }

  void skip_blank_lines() {
    while (pos_ < s_.size() && is_space(s_[pos_])) ++pos_;
  }
  void skip_space_and_comments() {
    for (;;) {
      while (pos_ < s_.size() && is_space(s_[pos_])) ++pos_;
      if (pos_ < s_.size() && s_[pos_] == ';') {
        while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
        continue;
      }
      return;
    }
  }

  std::string_view word() {
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (is_name_char(s_[pos_]) || s_[pos_] == '.' || s_[pos_] == '-' || s_[pos_] == '+'))
      ++pos_;
    return s_.substr(start, pos_ - start);
  }

  int add_node(std::size_t at) {
    if (p_.count >= kMaxNodes) {
      fail_at(at, "more than " + std::to_string(kMaxNodes) + " nodes");
      return -1;
    }
    const int i = p_.count++;
    p_.nodes[i] = Node{0, 0, 1, 0};
    node_pos_[i] = at;
    return i;
  }

  bool set_sig(int i, Op op, const Type* args, int arity, std::size_t at) {
    const int sig = find_signature(op, args, arity);
    if (sig < 0) return fail_at(at, signature_error(op, args, arity));
    p_.nodes[i].sig = static_cast<std::uint8_t>(sig);
    return true;
  }

  static std::string signature_error(Op op, const Type* args, int arity) {
    std::string got = "(";
    for (int k = 0; k < arity; ++k) got += std::string(k ? ", " : "") + type_name(args[k]);
    got += ")";
    std::string want;
    for (int s = 0; s < kSignatureCount; ++s) {
      const Signature& sig = kSignatures[s];
      if (sig.op != op) continue;
      want += want.empty() ? "(" : " or (";
      for (int k = 0; k < sig.arity; ++k) want += std::string(k ? ", " : "") + type_name(sig.args[k]);
      want += ")";
    }
    return std::string(op_name(op)) + " takes " + want + ", got " + got;
  }

  // One node at tree level `level` (ROOT is 1); reports its type.
  bool node(int level, Type& type) {
    skip_space_and_comments();
    const std::size_t at = pos_;
    if (level > kMaxDepth) return fail("tree deeper than " + std::to_string(kMaxDepth) + " levels");
    if (pos_ >= s_.size()) return fail("unexpected end of input: an argument is missing");
    const char c = s_[pos_];
    if (c == '(') return call(level, type);
    if (c == '[') return mask(type);
    if (c == ')') return fail("')' where an argument was expected");
    if (is_number_start(c)) {
      const std::string_view text = word();
      Fixed v;
      if (!parse_fixed(text, v))
        return fail_at(at, "bad number '" + text_excerpt(text) +
                               "' (a decimal in [-32768, 32767.99998] with at most 12 decimals)");
      const int i = add_node(at);
      if (i < 0) return false;
      p_.nodes[i].sig = static_cast<std::uint8_t>(first_signature(Op::Constant));
      p_.nodes[i].value = v;
      type = Type::Scalar;
      return true;
    }
    const std::string_view name = word();
    if (name.empty()) return fail("unexpected character '" + text_excerpt(std::string_view(&c, 1)) + "'");
    const int op = lookup(name);
    if (op >= 0 && is_bare_terminal(static_cast<Op>(op))) {
      if (is_state_op(static_cast<Op>(op)) && !state_format(static_cast<Op>(op))) return false;
      const int i = add_node(at);
      if (i < 0) return false;
      p_.nodes[i].sig = static_cast<std::uint8_t>(first_signature(static_cast<Op>(op)));
      type = kSignatures[p_.nodes[i].sig].ret;
      return true;
    }
    if (op >= 0)
      return fail_at(at, std::string(op_name(static_cast<Op>(op))) + " takes arguments: write (" +
                             op_name(static_cast<Op>(op)) + " ...)");
    return fail_at(at, unknown_name(name));
  }

  static int lookup(std::string_view name) {
    for (int k = 0; k < kOpCount; ++k)
      if (name == kOpNames[k]) return k;
    return -1;
  }

  static std::string unknown_name(std::string_view name) {
    std::string msg = "unknown primitive '" + text_excerpt(name) + "'";
    for (int k = 0; k < kOpCount; ++k)
      if (same_ignoring_case(name, kOpNames[k])) return msg + " (did you mean " + kOpNames[k] + "?)";
    return msg;
  }

  bool call(int level, Type& type) {
    const std::size_t at = pos_;
    ++pos_;  // '('
    skip_space_and_comments();
    const std::size_t name_at = pos_;
    const std::string_view name = word();
    if (name.empty()) return fail("expected a primitive's name after '('");
    const int opi = lookup(name);
    if (opi < 0) return fail_at(name_at, unknown_name(name));
    const Op op = static_cast<Op>(opi);
    if (is_bare_terminal(op))
      return fail_at(name_at, std::string(op_name(op)) + " takes no arguments: write " + op_name(op) + ", not (" +
                                  op_name(op) + ")");
    if (op == Op::Constant || op == Op::MaskConstant) return fail_at(name_at, unknown_name(name));
    if (op == Op::ROOT && level != 1) return fail_at(name_at, "ROOT may only stand at the top of the program");
    if (op != Op::ROOT && level == 1) return fail_at(name_at, "the program must be a ROOT expression");
    const int i = add_node(at);
    if (i < 0) return false;
    if (has_register(op) && !state_register(op, i)) return false;
    Type args[kMaxArity];
    int arity = 0;
    for (;;) {
      skip_space_and_comments();
      if (pos_ >= s_.size()) return fail_at(at, "unclosed '(': the input ends inside it");
      if (s_[pos_] == ')') break;
      if (arity == kMaxArity) return fail(std::string(op_name(op)) + " given too many arguments");
      if (!node(level + 1, args[arity])) return false;
      ++arity;
    }
    ++pos_;  // ')'
    if (!set_sig(i, op, args, arity, name_at)) return false;
    p_.nodes[i].size = static_cast<std::uint16_t>(p_.count - i);
    type = kSignatures[p_.nodes[i].sig].ret;
    return true;
  }

  // A state primitive in a file whose header says format 1.
  bool state_format(Op op) {
    if (version_ < kProgramFormatStateVersion)
      return fail(std::string(op_name(op)) + " needs program format " + std::to_string(kProgramFormatStateVersion) +
                  " (the header ';; korevo-program " + std::to_string(kProgramFormatStateVersion) + "')");
    return true;
  }

  // The register a state primitive names, right after its name.
  bool state_register(Op op, int i) {
    if (!state_format(op)) return false;
    skip_space_and_comments();
    const std::size_t reg_at = pos_;
    const std::string_view text = word();
    const bool digit = text.size() == 1 && text[0] >= '0' && text[0] <= '9';
    if (!digit || text[0] - '0' >= kStateRegisters)
      return fail_at(reg_at, std::string(op_name(op)) + " needs a register 0 to " +
                                 std::to_string(kStateRegisters - 1) + " first, got '" + text_excerpt(text) + "'");
    p_.nodes[i].value = text[0] - '0';
    return true;
  }

  bool mask(Type& type) {
    const std::size_t at = pos_;
    ++pos_;  // '['
    std::int8_t coef[kMaxMaskSide * kMaxMaskSide];
    int n = 0;
    for (;;) {
      skip_space_and_comments();
      if (pos_ >= s_.size()) return fail_at(at, "unclosed '[': the input ends inside the mask");
      if (s_[pos_] == ']') break;
      const std::size_t num_at = pos_;
      const std::string_view text = word();
      if (text.empty()) return fail("unexpected character '" + text_excerpt(s_.substr(pos_, 1)) + "' in a mask");
      int v = 0;
      bool neg = false;
      std::size_t k = 0;
      if (k < text.size() && (text[k] == '-' || text[k] == '+')) neg = text[k++] == '-';
      if (k == text.size() || text.size() - k > 3)
        return fail_at(num_at, "bad mask coefficient '" + text_excerpt(text) + "'");
      for (; k < text.size(); ++k) {
        if (text[k] < '0' || text[k] > '9') return fail_at(num_at, "bad mask coefficient '" + text_excerpt(text) + "'");
        v = v * 10 + (text[k] - '0');
      }
      if (neg) v = -v;
      if (v < kMaskCoefMin || v > kMaskCoefMax)
        return fail_at(num_at, "mask coefficient " + std::to_string(v) + " out of range [" +
                                   std::to_string(kMaskCoefMin) + ", " + std::to_string(kMaskCoefMax) + "]");
      if (n == kMaxMaskSide * kMaxMaskSide) return fail_at(at, "mask with more than 49 coefficients");
      coef[n++] = static_cast<std::int8_t>(v);
    }
    ++pos_;  // ']'
    const int side = n == 9 ? 3 : n == 25 ? 5 : n == 49 ? 7 : 0;
    if (side == 0) return fail_at(at, "a mask has 9, 25 or 49 coefficients, this one " + std::to_string(n));
    if (p_.mask_count >= kMaxMasks) return fail_at(at, "more than " + std::to_string(kMaxMasks) + " masks");
    Mask& m = p_.masks[p_.mask_count];
    m = Mask{};
    m.side = static_cast<std::uint8_t>(side);
    std::memcpy(m.coef, coef, static_cast<std::size_t>(n));
    const int i = add_node(at);
    if (i < 0) return false;
    p_.nodes[i].sig = static_cast<std::uint8_t>(first_signature(Op::MaskConstant));
    p_.nodes[i].value = p_.mask_count++;
    type = Type::Mask;
    return true;
  }

  std::string_view s_;
  Program& p_;
  Error& err_;
  std::size_t pos_ = 0;
  int version_ = kProgramFormatVersion;  // a list's expressions have no header: the newest
  std::size_t node_pos_[kMaxNodes] = {};
};

void format_node(const Program& p, int i, std::string& out) {
  const Signature& sig = p.signature(i);
  switch (sig.op) {
    case Op::Constant:
      out += format_fixed(p.nodes[i].value);
      return;
    case Op::IMAGE:
    case Op::LASTOMEGA:
    case Op::LASTV:
      out += op_name(sig.op);
      return;
    case Op::MaskConstant: {
      const Mask& m = p.masks[p.nodes[i].value];
      out += '[';
      for (int k = 0; k < m.side * m.side; ++k) {
        if (k) out += ' ';
        out += std::to_string(m.coef[k]);
      }
      out += ']';
      return;
    }
    default:
      break;
  }
  out += '(';
  out += op_name(sig.op);
  if (has_register(sig.op)) {
    out += ' ';
    out += std::to_string(p.nodes[i].value);
  }
  for (int k = 0, c = i + 1; k < sig.arity; ++k, c += p.nodes[c].size) {
    out += ' ';
    format_node(p, c, out);
  }
  out += ')';
}

constexpr std::int64_t kPow10[13] = {1,        10,        100,        1000,        10000,        100000,       1000000,
                                     10000000, 100000000, 1000000000, 10000000000, 100000000000, 1000000000000};

}  // namespace

int program_format_version(const Program& p) { return uses_state(p) ? kProgramFormatStateVersion : 1; }

bool parse_fixed(std::string_view t, Fixed& out) {
  std::size_t k = 0;
  bool neg = false;
  if (k < t.size() && (t[k] == '-' || t[k] == '+')) neg = t[k++] == '-';
  std::int64_t ip = 0, fp = 0;
  int int_digits = 0, frac_digits = 0;
  while (k < t.size() && t[k] >= '0' && t[k] <= '9') {
    if (++int_digits > 6) return false;
    ip = ip * 10 + (t[k++] - '0');
  }
  if (k < t.size() && t[k] == '.') {
    ++k;
    while (k < t.size() && t[k] >= '0' && t[k] <= '9') {
      if (++frac_digits > 12) return false;
      fp = fp * 10 + (t[k++] - '0');
    }
  }
  if (k != t.size() || int_digits + frac_digits == 0) return false;
  // raw = round((ip + fp / 10^d) * 65536), ties away from zero.
  const std::int64_t scale = kPow10[frac_digits];
  const std::int64_t frac_raw = (2 * fp * kOne + scale) / (2 * scale);
  const std::int64_t raw = ip * kOne + frac_raw;
  const std::int64_t v = neg ? -raw : raw;
  if (v > kFixedMax || v < kFixedMin) return false;
  out = static_cast<Fixed>(v);
  return true;
}

std::string format_fixed(Fixed v) {
  const std::uint64_t mag = fixed_abs(v);
  for (int d = 0; d <= 6; ++d) {
    const std::uint64_t scaled = (2 * mag * static_cast<std::uint64_t>(kPow10[d]) + kOne) / (2 * kOne);
    const std::uint64_t ip = scaled / static_cast<std::uint64_t>(kPow10[d]);
    const std::uint64_t fp = scaled % static_cast<std::uint64_t>(kPow10[d]);
    char buf[40];
    if (d == 0)
      std::snprintf(buf, sizeof buf, "%s%llu", v < 0 ? "-" : "", static_cast<unsigned long long>(ip));
    else
      std::snprintf(buf, sizeof buf, "%s%llu.%0*llu", v < 0 ? "-" : "", static_cast<unsigned long long>(ip), d,
                    static_cast<unsigned long long>(fp));
    Fixed back;
    if (parse_fixed(buf, back) && back == v) return buf;
  }
  return "0";  // unreachable: six decimals always round-trip a Q16.16 value
}

bool parse_program(std::string_view text, Program& out, Error& err, std::string_view source) {
  if (text.size() > kMaxProgramFileBytes) {
    err = {std::string(source), 0, 0, "program larger than " + std::to_string(kMaxProgramFileBytes) + " bytes"};
    return false;
  }
  Parser parser(text, out, err);
  if (parser.header() && parser.expression()) return true;
  err.file = source;
  return false;
}

bool parse_expression(std::string_view text, Program& out, Error& err, std::string_view source) {
  if (text.size() > kMaxProgramFileBytes) {
    err = {std::string(source), 0, 0, "program larger than " + std::to_string(kMaxProgramFileBytes) + " bytes"};
    return false;
  }
  Parser parser(text, out, err);
  if (parser.expression()) return true;
  err.file = source;
  return false;
}

bool is_list_filler(std::string_view line) {
  // program-format.md: empty, or ';' first; whitespace before either is an error.
  return line.empty() || line == "\r" || line[0] == ';';
}

std::string format_expression(const Program& p) {
  std::string out;
  if (p.count > 0) format_node(p, 0, out);
  return out;
}

std::string format_program(const Program& p, std::string_view comments) {
  std::string out = ";; korevo-program " + std::to_string(program_format_version(p)) + "\n";
  while (!comments.empty()) {
    const std::size_t nl = comments.find('\n');
    out += "; ";
    out += comments.substr(0, nl);
    out += '\n';
    if (nl == std::string_view::npos) break;
    comments.remove_prefix(nl + 1);
  }
  out += format_expression(p);
  out += '\n';
  return out;
}

}  // namespace korevo
