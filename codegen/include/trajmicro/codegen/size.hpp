// Symbolic sizes of the code generator: integer polynomials over named symbols.
//
// A model's sizes depend on a few runtime counts (n: live agents; E: edges, for graph models) and,
// inside a loop, on its index (t, i, ...). A Size is a polynomial in those symbols with integer
// coefficients, kept canonical (monomials as sorted symbol lists, zero terms dropped), so the
// kernels' FLOP formulas (kernels/include/trajmicro/kernels/reference.hpp, templated on the count
// type) can be evaluated on it directly and the emitter prints the same C++ for the same value.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace trajmicro::codegen {

class Size {
 public:
  Size(long long constant = 0);  // NOLINT: implicit, so kernel formulas mix literals and sizes
  static Size symbol(const std::string& name);

  friend Size operator+(const Size& a, const Size& b);
  friend Size operator*(const Size& a, const Size& b);
  friend Size operator-(const Size& a, const Size& b) { return a + b * Size(-1); }
  Size& operator+=(const Size& other) { return *this = *this + other; }
  friend bool operator==(const Size& a, const Size& b) { return a.terms_ == b.terms_; }

  bool is_constant() const;
  long long constant() const;                  // the value; throws CodegenError unless is_constant()
  bool uses(const std::string& symbol) const;  // does any monomial contain it?
  std::vector<std::string> symbols() const;    // sorted, each once

  // A C++ expression of type int (symbols as identifiers): the expression as built, with its
  // constant parts folded ("(t * 4 + h) * n * n").
  std::string cxx() const;
  // The polynomial in `symbol` alone as coefficients c[d] of symbol^d; throws CodegenError if any
  // other symbol occurs.
  std::vector<long long> coefficients(const std::string& symbol) const;
  double at(const std::map<std::string, double>& values) const;

 private:
  static Size product_terms(const Size& a, const Size& b);
  std::map<std::vector<std::string>, long long> terms_;  // monomial -> coefficient
  std::string text_;                                     // the source expression (unused for a constant)
  bool sum_ = false;  // text_ is a sum at its top level (needs parentheses in a product)
};

}  // namespace trajmicro::codegen
