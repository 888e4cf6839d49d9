#include "expression.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>

namespace flotsam {

namespace {

constexpr const char* functions1[] = {"sin", "cos", "tan", "asin", "acos", "atan", "exp", "log",
                                      "sqrt", "abs", "tanh", "cosh", "sinh"};
constexpr const char* functions2[] = {"min", "max", "atan2", "pow"};

double call1(int f, double x) {
  switch (f) {
    case 0: return std::sin(x);
    case 1: return std::cos(x);
    case 2: return std::tan(x);
    case 3: return std::asin(x);
    case 4: return std::acos(x);
    case 5: return std::atan(x);
    case 6: return std::exp(x);
    case 7: return std::log(x);
    case 8: return std::sqrt(x);
    case 9: return std::abs(x);
    case 10: return std::tanh(x);
    case 11: return std::cosh(x);
    default: return std::sinh(x);
  }
}

double call2(int f, double a, double b) {
  switch (f) {
    case 0: return std::min(a, b);
    case 1: return std::max(a, b);
    case 2: return std::atan2(a, b);
    default: return std::pow(a, b);
  }
}

// Recursive descent: sum := product (+|- product)*; product := unary (*|/ unary)*;
// unary := (+|-) unary | power; power := primary (^ unary)?  (so -2^2 = -4 and 2^-1 = 0.5).
class Parser {
 public:
  Parser(const std::string& text, const std::vector<std::string>& variables, std::vector<Expression::Node>& nodes)
      : s_(text), variables_(variables), nodes_(nodes) {}

  void parse() {
    skip();
    if (at_end()) throw ExpressionError("the formula is empty", 1);
    sum();
    skip();
    if (!at_end()) throw ExpressionError(fmt::format("unexpected '{}'", s_[i_]), i_ + 1);
  }

 private:
  const std::string& s_;
  const std::vector<std::string>& variables_;
  std::vector<Expression::Node>& nodes_;
  std::size_t i_ = 0;

  bool at_end() const { return i_ >= s_.size(); }
  void skip() {
    while (!at_end() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool accept(char c) {
    skip();
    if (!at_end() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  int add(Expression::Node n) {
    nodes_.push_back(n);
    return static_cast<int>(nodes_.size()) - 1;
  }
  int binary(Expression::Node::Kind k, int l, int r) { return add({k, 0, 0, l, r}); }

  int sum() {
    int l = product();
    for (;;) {
      if (accept('+')) l = binary(Expression::Node::add, l, product());
      else if (accept('-')) l = binary(Expression::Node::subtract, l, product());
      else return l;
    }
  }
  int product() {
    int l = unary();
    for (;;) {
      if (accept('*')) l = binary(Expression::Node::multiply, l, unary());
      else if (accept('/')) l = binary(Expression::Node::divide, l, unary());
      else return l;
    }
  }
  int unary() {
    if (accept('-')) return add({Expression::Node::negate, 0, 0, unary(), -1});
    if (accept('+')) return unary();
    return power();
  }
  int power() {
    const int base = primary();
    if (accept('^')) return binary(Expression::Node::power, base, unary());
    return base;
  }
  int primary() {
    skip();
    if (at_end()) throw ExpressionError("the formula ends where a number, a name or '(' was expected", i_ + 1);
    const std::size_t start = i_;
    const char c = s_[i_];
    if (accept('(')) {
      const int e = sum();
      if (!accept(')')) throw ExpressionError(fmt::format("'(' at column {} is not closed", start + 1), i_ + 1);
      return e;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      char* end = nullptr;
      const double v = std::strtod(s_.c_str() + i_, &end);
      const std::size_t used = static_cast<std::size_t>(end - (s_.c_str() + i_));
      if (used == 0) throw ExpressionError(fmt::format("'{}' is not a number", c), i_ + 1);
      i_ += used;
      return add({Expression::Node::number, v, 0, -1, -1});
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      while (!at_end() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) ++i_;
      const std::string name = s_.substr(start, i_ - start);
      if (accept('(')) return call(name, start);
      const auto v = std::find(variables_.begin(), variables_.end(), name);
      if (v != variables_.end())
        return add({Expression::Node::variable, 0, static_cast<int>(v - variables_.begin()), -1, -1});
      if (name == "pi") return add({Expression::Node::number, std::numbers::pi, 0, -1, -1});
      throw ExpressionError(fmt::format("unknown name '{}' (known: {}{}pi)", name, fmt::join(variables_, ", "),
                                        variables_.empty() ? "" : ", "),
                            start + 1);
    }
    throw ExpressionError(fmt::format("unexpected '{}' where a number, a name or '(' was expected", c), i_ + 1);
  }
  int call(const std::string& name, std::size_t start) {
    const auto index = [&](const auto& list) {
      const auto f = std::find_if(std::begin(list), std::end(list), [&](const char* n) { return name == n; });
      return f == std::end(list) ? -1 : static_cast<int>(f - std::begin(list));
    };
    const int f1 = index(functions1), f2 = index(functions2);
    if (f1 < 0 && f2 < 0)
      throw ExpressionError(fmt::format("unknown function '{}' (known: {}, {})", name, fmt::join(functions1, ", "),
                                        fmt::join(functions2, ", ")),
                            start + 1);
    const int a = sum();
    int b = -1;
    if (f2 >= 0) {
      if (!accept(',')) throw ExpressionError(fmt::format("{}() takes two arguments", name), i_ + 1);
      b = sum();
    }
    if (!accept(')'))
      throw ExpressionError(fmt::format("{}() takes {} argument{}; ')' expected", name, f2 >= 0 ? "two" : "one",
                                        f2 >= 0 ? "s" : ""),
                            i_ + 1);
    return f2 >= 0 ? add({Expression::Node::call2, 0, f2, a, b}) : add({Expression::Node::call1, 0, f1, a, -1});
  }
};

}  // namespace

Expression::Expression(const std::string& text, const std::vector<std::string>& variables)
    : text_(text), variables_(variables) {
  Parser(text_, variables_, nodes_).parse();
}

bool Expression::uses(const std::string& variable) const {
  const auto v = std::find(variables_.begin(), variables_.end(), variable);
  if (v == variables_.end()) return false;
  const int index = static_cast<int>(v - variables_.begin());
  return std::any_of(nodes_.begin(), nodes_.end(),
                     [&](const Node& n) { return n.kind == Node::variable && n.index == index; });
}

double Expression::evaluate(const std::vector<double>& values) const {
  if (nodes_.empty()) throw std::logic_error("evaluating an empty formula");
  return eval(static_cast<int>(nodes_.size()) - 1, values);
}

double Expression::eval(int node, const std::vector<double>& values) const {
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  switch (n.kind) {
    case Node::number: return n.value;
    case Node::variable: return values.at(static_cast<std::size_t>(n.index));
    case Node::add: return eval(n.left, values) + eval(n.right, values);
    case Node::subtract: return eval(n.left, values) - eval(n.right, values);
    case Node::multiply: return eval(n.left, values) * eval(n.right, values);
    case Node::divide: return eval(n.left, values) / eval(n.right, values);
    case Node::power: return std::pow(eval(n.left, values), eval(n.right, values));
    case Node::negate: return -eval(n.left, values);
    case Node::call1: return call1(n.index, eval(n.left, values));
    case Node::call2: return call2(n.index, eval(n.left, values), eval(n.right, values));
  }
  return 0;
}

}  // namespace flotsam
