// An arithmetic formula of a scene (an analytic reference of a validation entry, `0.5 * g * t^2`):
// numbers, named variables, + - * / ^, parentheses and the functions sin cos tan asin acos atan exp log
// sqrt abs tanh cosh sinh, min(a, b), max(a, b), atan2(y, x), pow(a, b). Parsed once into a tree,
// evaluated at every sample; pi is known.
#pragma once
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace flotsam {

// What is wrong with a formula and where: `column` counts from 1 within the formula's text.
struct ExpressionError : std::runtime_error {
  ExpressionError(const std::string& what, std::size_t column)
      : std::runtime_error(what), column(column) {}
  std::size_t column;
};

class Expression {
 public:
  Expression() = default;
  // `variables` names what evaluate() is given, in that order; any other name is an error.
  Expression(const std::string& text, const std::vector<std::string>& variables);
  double evaluate(const std::vector<double>& values) const;
  const std::string& text() const { return text_; }
  bool empty() const { return nodes_.empty(); }
  // Whether the formula reads this variable (a reference without t is a constant).
  bool uses(const std::string& variable) const;

  struct Node {
    enum Kind { number, variable, add, subtract, multiply, divide, power, negate, call1, call2 } kind;
    double value = 0;        // number
    int index = 0;           // variable: its position; call: the function
    int left = -1, right = -1;  // operands (negate and call1: left only)
  };

 private:
  std::string text_;
  std::vector<std::string> variables_;
  std::vector<Node> nodes_;  // the root is the last node
  double eval(int node, const std::vector<double>& values) const;
};

}  // namespace flotsam
