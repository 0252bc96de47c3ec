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
  return s;
}

Size operator+(const Size& a, const Size& b) {
  Size sum = a;
  for (const auto& [monomial, c] : b.terms_) {
    const long long v = (sum.terms_[monomial] += c);
    if (v == 0) sum.terms_.erase(monomial);
  }
  return sum;
}

Size operator*(const Size& a, const Size& b) {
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

namespace {

using Terms = std::map<std::vector<std::string>, long long>;

// Factored form: the symbol in the most terms (ties: the first by name) is taken out of them,
// P = Q * s + R, recursively, so (4 t + h) n n prints as "(4 * t + h) * n * n" and costs the
// multiplications its structure needs, not one per monomial.
std::string factored(const Terms& terms, bool* is_sum) {
  if (terms.empty()) {
    *is_sum = false;
    return "0";
  }
  std::map<std::string, int> count;
  for (const auto& [m, c] : terms) {
    for (const auto& s : std::set<std::string>(m.begin(), m.end())) ++count[s];
  }
  std::string pick;
  int best = 0;
  for (const auto& [s, k] : count) {
    if (k > best) pick = s, best = k;
  }
  if (best <= 1) {  // no shared symbol: a plain sum of monomials, highest degree first
    std::vector<std::pair<std::vector<std::string>, long long>> order(terms.begin(), terms.end());
    std::stable_sort(order.begin(), order.end(), [](const auto& x, const auto& y) { return x.first.size() > y.first.size(); });
    std::string text;
    for (const auto& [m, c] : order) {
      const long long magnitude = c < 0 ? -c : c;
      text += text.empty() ? (c < 0 ? "-" : "") : (c < 0 ? " - " : " + ");
      std::string term = (magnitude != 1 || m.empty()) ? std::to_string(magnitude) : "";
      for (const auto& s : m) term += (term.empty() ? "" : " * ") + s;
      text += term;
    }
    *is_sum = terms.size() > 1;
    return text;
  }
  Terms with, without;
  for (const auto& [m, c] : terms) {
    const auto at = std::find(m.begin(), m.end(), pick);
    if (at == m.end()) {
      without[m] = c;
    } else {
      std::vector<std::string> rest = m;
      rest.erase(rest.begin() + (at - m.begin()));
      with[rest] = c;
    }
  }
  bool inner_sum = false;
  const std::string q = factored(with, &inner_sum);
  std::string text = q == "1" ? pick : (inner_sum ? "(" + q + ")" : q) + " * " + pick;
  if (!without.empty()) {
    bool rest_sum = false;
    const std::string r = factored(without, &rest_sum);
    text += r[0] == '-' ? " - " + r.substr(1) : " + " + r;
  }
  *is_sum = !without.empty();
  return text;
}

}  // namespace

std::string Size::cxx() const {
  bool is_sum = false;
  return factored(terms_, &is_sum);
}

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
