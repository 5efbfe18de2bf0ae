#include "analysis/models/formula.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <limits>
#include <memory>
#include <set>

namespace heritage::analysis::models {

namespace {

enum class Tok { name, number, tilde, plus, minus, star, colon, slash, caret, bar, dbar, lparen, rparen, end };

struct Token {
  Tok kind = Tok::end;
  std::string text;
  size_t column = 0;  // 1-based
};

std::string describe(const Token& t) {
  if (t.kind == Tok::end) return "end of formula";
  return "'" + t.text + "' at column " + std::to_string(t.column);
}

common::Error formula_error(std::string reason) { return common::bad_input("--formula", "", std::move(reason)); }

common::Result<std::vector<Token>> tokenize(std::string_view s) {
  std::vector<Token> out;
  size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      ++i;
      continue;
    }
    Token t;
    t.column = i + 1;
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '.' || c == '_') {
      size_t j = i;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '.' || s[j] == '_')) ++j;
      t.kind = Tok::name;
      t.text = std::string(s.substr(i, j - i));
      i = j;
    } else if (c == '`') {
      const size_t j = s.find('`', i + 1);
      if (j == std::string_view::npos) return formula_error("unterminated '`' at column " + std::to_string(i + 1));
      t.kind = Tok::name;
      t.text = std::string(s.substr(i + 1, j - i - 1));
      if (t.text.empty()) return formula_error("empty name '``' at column " + std::to_string(i + 1));
      i = j + 1;
    } else if (std::isdigit(static_cast<unsigned char>(c))) {
      size_t j = i;
      while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || s[j] == '.')) ++j;
      t.kind = Tok::number;
      t.text = std::string(s.substr(i, j - i));
      i = j;
    } else {
      t.text = std::string(1, c);
      switch (c) {
        case '~': t.kind = Tok::tilde; break;
        case '+': t.kind = Tok::plus; break;
        case '-': t.kind = Tok::minus; break;
        case '*': t.kind = Tok::star; break;
        case ':': t.kind = Tok::colon; break;
        case '/': t.kind = Tok::slash; break;
        case '^': t.kind = Tok::caret; break;
        case '(': t.kind = Tok::lparen; break;
        case ')': t.kind = Tok::rparen; break;
        case '|':
          if (i + 1 < s.size() && s[i + 1] == '|') {
            t.kind = Tok::dbar;
            t.text = "||";
            ++i;
          } else {
            t.kind = Tok::bar;
          }
          break;
        default:
          return formula_error("unexpected '" + t.text + "' at column " + std::to_string(t.column));
      }
      ++i;
    }
    out.push_back(std::move(t));
  }
  Token end;
  end.column = s.size() + 1;
  out.push_back(end);
  return out;
}

// The parsed right-hand side, before R's expansion.
struct Node {
  enum class Kind { var, number, binary, bar, neg } kind = Kind::var;
  Token token;                         // the name, number or operator
  std::unique_ptr<Node> left, right;   // binary: both; bar: effects (left), group (right); neg: left
  bool double_bar = false;
  int depth = 1;                       // of the tree below, this node included
};

// Bounds that keep parsing and expansion linear in the input and their
// recursion within the stack: a formula whose tree is deeper, whose
// parentheses nest deeper, or that expands to more terms (a product of more
// than nine variables does) is refused with a reason, not parsed.
constexpr int kMaxDepth = 1024;
constexpr int kMaxNesting = 64;
constexpr std::size_t kMaxTerms = 512;

int depth_of(const std::unique_ptr<Node>& n) { return n ? n->depth : 0; }
using NodePtr = std::unique_ptr<Node>;

class Parser {
 public:
  explicit Parser(std::vector<Token> toks) : t_(std::move(toks)) {}

  common::Result<NodePtr> sum(bool allow_bar) {
    NodePtr lhs;
    if (peek().kind == Tok::minus) {  // a leading "-1"
      Token op = next();
      auto operand = product(allow_bar);
      if (!operand) return operand.error();
      lhs = std::make_unique<Node>();
      lhs->kind = Node::Kind::neg;
      lhs->token = op;
      lhs->left = std::move(*operand);
      lhs->depth = 1 + depth_of(lhs->left);
    } else {
      auto first = product(allow_bar);
      if (!first) return first.error();
      lhs = std::move(*first);
    }
    while (peek().kind == Tok::plus || peek().kind == Tok::minus) {
      Token op = next();
      auto rhs = product(allow_bar);
      if (!rhs) return rhs.error();
      auto joined = binary(op, std::move(lhs), std::move(*rhs));
      if (!joined) return joined.error();
      lhs = std::move(*joined);
    }
    return lhs;
  }

  const Token& peek() const { return t_[pos_]; }
  Token next() { return t_[pos_ < t_.size() - 1 ? pos_++ : pos_]; }

 private:
  static common::Result<NodePtr> binary(Token op, NodePtr l, NodePtr r) {
    auto n = std::make_unique<Node>();
    n->kind = Node::Kind::binary;
    n->depth = 1 + std::max(depth_of(l), depth_of(r));
    if (n->depth > kMaxDepth)
      return formula_error("more than " + std::to_string(kMaxDepth) + " operators in a chain at " + describe(op));
    n->token = std::move(op);
    n->left = std::move(l);
    n->right = std::move(r);
    return n;
  }

  common::Result<NodePtr> product(bool allow_bar) {
    auto lhs = interaction(allow_bar);
    if (!lhs) return lhs.error();
    NodePtr n = std::move(*lhs);
    while (peek().kind == Tok::star || peek().kind == Tok::slash) {
      Token op = next();
      auto rhs = interaction(allow_bar);
      if (!rhs) return rhs.error();
      auto joined = binary(op, std::move(n), std::move(*rhs));
      if (!joined) return joined.error();
      n = std::move(*joined);
    }
    return n;
  }

  common::Result<NodePtr> interaction(bool allow_bar) {
    auto lhs = power(allow_bar);
    if (!lhs) return lhs.error();
    NodePtr n = std::move(*lhs);
    while (peek().kind == Tok::colon) {
      Token op = next();
      auto rhs = power(allow_bar);
      if (!rhs) return rhs.error();
      auto joined = binary(op, std::move(n), std::move(*rhs));
      if (!joined) return joined.error();
      n = std::move(*joined);
    }
    return n;
  }

  common::Result<NodePtr> power(bool allow_bar) {
    auto lhs = primary(allow_bar);
    if (!lhs) return lhs.error();
    NodePtr n = std::move(*lhs);
    if (peek().kind == Tok::caret) {
      Token op = next();
      if (peek().kind != Tok::number) return formula_error("expected a whole number after '^', got " + describe(peek()));
      auto rhs = std::make_unique<Node>();
      rhs->kind = Node::Kind::number;
      rhs->token = next();
      auto joined = binary(op, std::move(n), std::move(rhs));
      if (!joined) return joined.error();
      n = std::move(*joined);
    }
    return n;
  }

  common::Result<NodePtr> primary(bool allow_bar) {
    const Token& t = peek();
    if (t.kind == Tok::name || t.kind == Tok::number) {
      auto n = std::make_unique<Node>();
      n->kind = t.kind == Tok::name ? Node::Kind::var : Node::Kind::number;
      n->token = next();
      if (n->kind == Node::Kind::number && n->token.text != "0" && n->token.text != "1")
        return formula_error("unexpected number " + describe(n->token) + " (only 0 and 1 mean something in a formula)");
      if (n->kind == Node::Kind::var && peek().kind == Tok::lparen)
        return formula_error("unsupported function call " + describe(n->token) +
                             " (transform the response with --transform or log(y) on the left of '~')");
      return n;
    }
    if (t.kind == Tok::lparen) {
      const Token open = next();
      if (++nesting_ > kMaxNesting)
        return formula_error("parentheses nested more than " + std::to_string(kMaxNesting) + " deep at column " +
                             std::to_string(open.column));
      auto inner = sum(false);
      if (!inner) return inner.error();
      NodePtr n = std::move(*inner);
      if (peek().kind == Tok::bar || peek().kind == Tok::dbar) {
        const Token bar = next();
        if (!allow_bar)
          return formula_error("a random-effects term " + describe(bar) +
                               " must stand on its own, added to the fixed part");
        auto group = sum(false);
        if (!group) return group.error();
        auto b = std::make_unique<Node>();
        b->kind = Node::Kind::bar;
        b->token = bar;
        b->double_bar = bar.kind == Tok::dbar;
        b->left = std::move(n);
        b->right = std::move(*group);
        b->depth = 1 + std::max(depth_of(b->left), depth_of(b->right));
        n = std::move(b);
      }
      if (peek().kind != Tok::rparen)
        return formula_error("expected ')' to close '(' at column " + std::to_string(open.column) + ", got " +
                             describe(peek()));
      next();
      --nesting_;
      return n;
    }
    return formula_error("unexpected " + describe(t));
  }

  std::vector<Token> t_;
  size_t pos_ = 0;
  int nesting_ = 0;
};

// R's expansion of a bar-free expression into terms over variable ids.
using VarSet = std::vector<int>;  // sorted ids

struct Expansion {
  std::vector<VarSet> terms;  // the empty set is the intercept
  bool no_intercept = false;  // a "0" or "-1" was seen
};

class Expander {
 public:
  // The ids follow first appearance across every expansion this expander does.
  int id(const std::string& name) {
    auto it = std::find(names_.begin(), names_.end(), name);
    if (it != names_.end()) return static_cast<int>(it - names_.begin());
    names_.push_back(name);
    return static_cast<int>(names_.size() - 1);
  }
  const std::string& name(int id) const { return names_[static_cast<size_t>(id)]; }

  common::Result<Expansion> expand(const Node& n) {
    using K = Node::Kind;
    Expansion e;
    switch (n.kind) {
      case K::var:
        e.terms.push_back({id(n.token.text)});
        return e;
      case K::number:
        if (n.token.text == "0") e.no_intercept = true;
        else e.terms.push_back({});
        return e;
      case K::bar:
        return formula_error("a random-effects term " + describe(n.token) + " cannot be nested in another term");
      case K::neg: {
        auto r = expand(*n.left);
        if (!r) return r.error();
        return subtract(e, *r, n.token);
      }
      case K::binary:
        break;
    }
    auto l = expand(*n.left);
    if (!l) return l.error();
    if (n.token.kind == Tok::caret) {
      // The power, saturated: a number too large for a long long is as good
      // as one at least the number of variables, beyond which no new term
      // appears, so the loop is bounded by that count.
      const std::string& digits = n.right->token.text;
      long long k = 0;
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), k);
      if (ec == std::errc::result_out_of_range) k = std::numeric_limits<long long>::max();
      else if (ec != std::errc() || end != digits.data() + digits.size() || k < 1)
        return formula_error("invalid power " + describe(n.right->token) + " (a whole number of at least 1)");
      std::set<int> variables;
      for (const auto& t : l->terms) variables.insert(t.begin(), t.end());
      const long long rounds = std::min<long long>(k, static_cast<long long>(std::max<std::size_t>(variables.size(), 1)));
      Expansion acc = *l;
      for (long long i = 1; i < rounds; ++i) {
        const std::size_t before = acc.terms.size();
        acc = add(acc, cross(acc, *l));
        if (acc.terms.size() > kMaxTerms) return bounded(std::move(acc), n.token);
        if (acc.terms.size() == before) break;  // a fixed point: further rounds add nothing
      }
      // No filter by degree: R keeps a base term's own high-order terms
      // ((a:b:c + d)^2 is d + a:b:c + a:b:c:d); main effects alone cross to
      // degree k at most, as (a+b+c)^2 does.
      return acc;
    }
    auto r = expand(*n.right);
    if (!r) return r.error();
    switch (n.token.kind) {
      case Tok::plus: return bounded(add(*l, *r), n.token);
      case Tok::minus: return subtract(*l, *r, n.token);
      case Tok::colon: return bounded(cross(*l, *r), n.token);
      case Tok::star: return bounded(add(add(*l, *r), cross(*l, *r)), n.token);
      case Tok::slash: {  // a/b = a + (all of a):b
        Expansion all_of_left;
        VarSet u;
        for (const auto& t : l->terms) u.insert(u.end(), t.begin(), t.end());
        all_of_left.terms.push_back(normalise(u));
        return bounded(add(*l, cross(all_of_left, *r)), n.token);
      }
      default:
        return formula_error("unexpected " + describe(n.token));
    }
  }

  static common::Result<Expansion> bounded(Expansion e, const Token& op) {
    if (e.terms.size() > kMaxTerms)
      return formula_error("the formula expands to more than " + std::to_string(kMaxTerms) + " terms at " + describe(op));
    return e;
  }

  static VarSet normalise(VarSet v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  }

 private:
  static void push_unique(std::vector<VarSet>& terms, VarSet v) {
    if (std::find(terms.begin(), terms.end(), v) == terms.end()) terms.push_back(std::move(v));
  }
  static Expansion add(const Expansion& a, const Expansion& b) {
    Expansion e = a;
    e.no_intercept = a.no_intercept || b.no_intercept;
    for (const auto& t : b.terms) push_unique(e.terms, t);
    return e;
  }
  static Expansion cross(const Expansion& a, const Expansion& b) {
    Expansion e;
    e.no_intercept = a.no_intercept || b.no_intercept;
    std::set<VarSet> seen;  // at most |a| x |b| lookups of log(kMaxTerms) each (a linear search was a fuzz timeout)
    for (const auto& x : a.terms)
      for (const auto& y : b.terms) {
        VarSet u = x;
        u.insert(u.end(), y.begin(), y.end());
        u = normalise(std::move(u));
        if (seen.insert(u).second) e.terms.push_back(std::move(u));
        if (e.terms.size() > kMaxTerms) return e;  // refused by bounded()
      }
    return e;
  }
  static common::Result<Expansion> subtract(const Expansion& a, const Expansion& b, const Token& op) {
    Expansion e = a;
    for (const auto& t : b.terms) {
      if (t.empty()) {
        e.no_intercept = true;
        continue;
      }
      auto it = std::find(e.terms.begin(), e.terms.end(), t);
      if (it == e.terms.end())
        return formula_error("the term removed by " + describe(op) + " is not in the formula");
      e.terms.erase(it);
    }
    if (b.no_intercept) return formula_error("'- 0' at column " + std::to_string(op.column) + " means nothing");
    return e;
  }

  std::vector<std::string> names_;
};

TermList to_term_list(const Expansion& e, const Expander& x) {
  TermList list;
  std::vector<VarSet> terms;
  for (const auto& t : e.terms)
    if (!t.empty()) terms.push_back(t);
  list.intercept = !e.no_intercept;
  // R: degree first, then order of appearance (stable).
  std::stable_sort(terms.begin(), terms.end(), [](const VarSet& a, const VarSet& b) { return a.size() < b.size(); });
  for (const auto& t : terms) {
    Term term;
    for (int id : t) term.variables.push_back(x.name(id));
    list.terms.push_back(std::move(term));
  }
  return list;
}

// Splits the top-level sum of the right-hand side into bar terms and the rest.
void collect(NodePtr n, std::vector<NodePtr>& bars, NodePtr& fixed, bool negated_context) {
  if (n->kind == Node::Kind::binary && n->token.kind == Tok::plus) {
    collect(std::move(n->left), bars, fixed, negated_context);
    collect(std::move(n->right), bars, fixed, negated_context);
    return;
  }
  if (n->kind == Node::Kind::bar && !negated_context) {
    bars.push_back(std::move(n));
    return;
  }
  if (!fixed) {
    fixed = std::move(n);
    return;
  }
  auto plus = std::make_unique<Node>();
  plus->kind = Node::Kind::binary;
  plus->token.kind = Tok::plus;
  plus->token.text = "+";
  plus->left = std::move(fixed);
  plus->right = std::move(n);
  fixed = std::move(plus);
}

common::Result<std::vector<std::vector<std::string>>> grouping(const Node& g) {
  // g, g1:g2, g1/g2 (= g1 + g1:g2) and sums of those.
  Expander x;
  auto e = x.expand(g);
  if (!e) return e.error();
  std::vector<std::vector<std::string>> out;
  if (e->no_intercept) return formula_error("a grouping factor cannot be 0 (" + describe(g.token) + ")");
  for (const auto& t : e->terms) {
    if (t.empty()) return formula_error("a grouping factor cannot be 1 (" + describe(g.token) + ")");
    // Keep the order in which the variables were written (g1:g2).
    std::vector<std::string> names;
    for (int id : t) names.push_back(x.name(id));
    out.push_back(std::move(names));
  }
  return out;
}

// A name as R deparses it: backquoted unless the lexer above reads it as a
// plain name (so every printed formula parses back to the same variables).
std::string r_name(const std::string& name) {
  auto plain_start = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '.' || c == '_'; };
  auto plain = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_'; };
  if (!name.empty() && plain_start(name[0]) && std::all_of(name.begin(), name.end(), plain)) return name;
  return "`" + name + "`";
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& v : names) {
    if (!s.empty()) s += ':';
    s += r_name(v);
  }
  return s;
}

}  // namespace

std::string Term::label() const { return joined(variables); }

std::string TermList::text() const {
  std::string s = intercept ? "1" : "0";
  for (const auto& t : terms) s += " + " + t.label();
  return s;
}

std::string RandomTerm::group_label() const { return joined(group); }

std::string RandomTerm::text() const {
  std::string lhs;
  for (const auto& t : effects.terms) lhs += (lhs.empty() ? "" : " + ") + t.label();
  if (!effects.intercept) lhs = "0 + " + lhs;
  else if (lhs.empty()) lhs = "1";
  return "(" + lhs + " | " + group_label() + ")";
}

std::string Formula::fixed_text() const {
  std::string lhs = response_transform.empty() ? r_name(response) : response_transform + "(" + r_name(response) + ")";
  std::string rhs;
  for (const auto& t : fixed.terms) rhs += (rhs.empty() ? "" : " + ") + t.label();
  if (!fixed.intercept) rhs = rhs.empty() ? "0" : "0 + " + rhs;
  if (rhs.empty()) rhs = "1";
  return lhs + " ~ " + rhs;
}

std::string Formula::lme4_text() const {
  std::string s = fixed_text();
  for (const auto& r : random) s += " + " + r.text();
  return s;
}

std::vector<std::string> Formula::variables() const {
  std::vector<std::string> out{response};
  auto add = [&](const std::string& v) {
    if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  };
  for (const auto& t : fixed.terms)
    for (const auto& v : t.variables) add(v);
  for (const auto& r : random) {
    for (const auto& t : r.effects.terms)
      for (const auto& v : t.variables) add(v);
    for (const auto& g : r.group) add(g);
  }
  return out;
}

common::Result<Formula> parse_formula(std::string_view text) {
  auto toks = tokenize(text);
  if (!toks) return toks.error();
  Formula f;
  f.text = std::string(text);
  Parser p(std::move(*toks));
  // Response: name or log(name).
  Token r = p.next();
  if (r.kind != Tok::name) return formula_error("expected the response before '~', got " + describe(r));
  if (p.peek().kind == Tok::lparen) {
    if (r.text != "log") return formula_error("unsupported function " + describe(r) + " on the response (only log)");
    p.next();
    Token inner = p.next();
    if (inner.kind != Tok::name) return formula_error("expected a column name inside log(), got " + describe(inner));
    Token close = p.next();
    if (close.kind != Tok::rparen) return formula_error("expected ')' after log(" + inner.text + "), got " + describe(close));
    f.response_transform = "log";
    f.response = inner.text;
  } else {
    f.response = r.text;
  }
  Token tilde = p.next();
  if (tilde.kind != Tok::tilde) return formula_error("expected '~' after the response, got " + describe(tilde));
  if (p.peek().kind == Tok::end) return formula_error("nothing after '~'");
  auto rhs = p.sum(true);
  if (!rhs) return rhs.error();
  if (p.peek().kind != Tok::end) return formula_error("unexpected " + describe(p.peek()));

  std::vector<NodePtr> bars;
  NodePtr fixed;
  collect(std::move(*rhs), bars, fixed, false);
  Expander fx;
  if (fixed) {
    auto e = fx.expand(*fixed);
    if (!e) return e.error();
    f.fixed = to_term_list(*e, fx);
  }
  for (const auto& t : f.fixed.terms)
    for (const auto& v : t.variables)
      if (v == f.response) return formula_error("the response '" + v + "' is also a predictor");

  for (const auto& b : bars) {
    Expander rx;
    auto e = rx.expand(*b->left);
    if (!e) return e.error();
    auto groups = grouping(*b->right);
    if (!groups) return groups.error();
    TermList effects = to_term_list(*e, rx);
    for (const auto& g : *groups) {
      if (!b->double_bar) {
        RandomTerm rt;
        rt.effects = effects;
        rt.group = g;
        f.random.push_back(std::move(rt));
        continue;
      }
      // (x||g): (1|g) + (0 + x|g) for every term x.
      if (effects.intercept) {
        RandomTerm rt;
        rt.group = g;
        f.random.push_back(std::move(rt));
      }
      for (const auto& t : effects.terms) {
        RandomTerm rt;
        rt.effects.intercept = false;
        rt.effects.terms.push_back(t);
        rt.group = g;
        f.random.push_back(std::move(rt));
      }
    }
  }
  for (const auto& rt : f.random)
    if (!rt.effects.intercept && rt.effects.terms.empty())
      return formula_error("the random-effects term " + rt.text() + " has no effects");
  if (f.fixed.terms.size() + f.random.size() > kMaxTerms)
    return formula_error("the formula expands to more than " + std::to_string(kMaxTerms) + " fixed and random terms");
  return f;
}

}  // namespace heritage::analysis::models
