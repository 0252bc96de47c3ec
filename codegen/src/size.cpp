#include "trajmicro/codegen/size.hpp"

#include <algorithm>
#include <set>

#include "trajmicro/codegen/graph.hpp"

namespace trajmicro::codegen {

Size::Size(long long constant) {
  if (constant != 0) terms_[{}] = constant;
}

Size Size::symbol(const std::string& name) {
  Size s;
  s.terms_[{name}] = 1;
  s.text_ = name;
  return s;
}

Size operator+(const Size& a, const Size& b) {
  Size sum = a;
  for (const auto& [monomial, c] : b.terms_) {
    const long long v = (sum.terms_[monomial] += c);
    if (v == 0) sum.terms_.erase(monomial);
  }
  if (sum.is_constant() || a == Size(0) || b == Size(0)) {
    sum.text_ = sum.is_constant() ? "" : (a == Size(0) ? b.text_ : a.text_);
    sum.sum_ = !sum.is_constant() && (a == Size(0) ? b.sum_ : a.sum_);
  } else {
    sum.text_ = a.cxx() + " + " + b.cxx();
    sum.sum_ = true;
  }
  return sum;
}

Size operator*(const Size& a, const Size& b) {
  Size product = Size::product_terms(a, b);
  if (!product.is_constant()) {
    if (a == Size(1) || b == Size(1)) {
      product.text_ = a == Size(1) ? b.text_ : a.text_;
      product.sum_ = a == Size(1) ? b.sum_ : a.sum_;
    } else {
      auto operand = [](const Size& s) {
        if (!s.sum_) return s.cxx();
        std::string wrapped(1, '(');  // appended piecewise: GCC 12's -Wrestrict misfires on "(" + std::string
        wrapped += s.cxx();
        wrapped += ')';
        return wrapped;
      };
      product.text_ = operand(a) + " * " + operand(b);
    }
  }
  return product;
}

Size Size::product_terms(const Size& a, const Size& b) {
  Size product;
  for (const auto& [ma, ca] : a.terms_) {
    for (const auto& [mb, cb] : b.terms_) {
      std::vector<std::string> m = ma;
      m.insert(m.end(), mb.begin(), mb.end());
      std::sort(m.begin(), m.end());
      const long long v = (product.terms_[m] += ca * cb);
      if (v == 0) product.terms_.erase(m);
    }
  }
  return product;
}

bool Size::is_constant() const { return terms_.empty() || (terms_.size() == 1 && terms_.begin()->first.empty()); }

long long Size::constant() const {
  if (!is_constant()) throw CodegenError("size " + cxx() + " is not a constant");
  return terms_.empty() ? 0 : terms_.begin()->second;
}

bool Size::uses(const std::string& symbol) const {
  for (const auto& [m, c] : terms_) {
    if (std::find(m.begin(), m.end(), symbol) != m.end()) return true;
  }
  return false;
}

std::vector<std::string> Size::symbols() const {
  std::set<std::string> all;
  for (const auto& [m, c] : terms_) all.insert(m.begin(), m.end());
  return {all.begin(), all.end()};
}

std::string Size::cxx() const { return is_constant() ? std::to_string(constant()) : text_; }

std::vector<long long> Size::coefficients(const std::string& symbol) const {
  std::vector<long long> c(1, 0);
  for (const auto& [m, v] : terms_) {
    for (const auto& s : m) {
      if (s != symbol) throw CodegenError("size " + cxx() + " depends on '" + s + "', not only on " + symbol);
    }
    if (c.size() <= m.size()) c.resize(m.size() + 1, 0);
    c[m.size()] += v;
  }
  return c;
}

double Size::at(const std::map<std::string, double>& values) const {
  double sum = 0.0;
  for (const auto& [m, c] : terms_) {
    double term = static_cast<double>(c);
    for (const auto& s : m) {
      const auto it = values.find(s);
      if (it == values.end()) throw CodegenError("size " + cxx() + " needs a value for '" + s + "'");
      term *= it->second;
    }
    sum += term;
  }
  return sum;
}

}  // namespace trajmicro::codegen
