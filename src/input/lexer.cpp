#include "input/lexer.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace cleave::deck {

namespace {
constexpr std::string_view kTriple = "\"\"\"";

int col_at(int base_col, size_t off) { return base_col >= 0 ? base_col + static_cast<int>(off) : -1; }

// Length of the valid UTF-8 sequence starting at s[i], or 0 if s[i] starts an invalid one.
size_t utf8_length(std::string_view s, size_t i) {
  auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  unsigned char c = b(i);
  if (c < 0x80) return c == 0 ? 0 : 1;
  size_t n;
  unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the first continuation byte
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;  // overlong
    if (c == 0xED) hi = 0x9F;  // surrogates
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (size_t k = 2; k < n; ++k)
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  return n;
}
}  // namespace

std::string_view trim_right(std::string_view s) {
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

std::string_view trim(std::string_view s) {
  s = trim_right(s);
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  return s;
}

void QuoteScanner::feed(std::string_view t) {
  size_t i = pos_;
  while (i < t.size()) {
    char c = t[i];
    switch (state_) {
      case State::Normal:
        if (c == '#') {
          state_ = State::Comment;
          comment_at_ = i;
        } else if (c == '\'') {
          state_ = State::Single;
          open_at_ = i;
        } else if (c == '"') {
          open_at_ = i;
          if (t.substr(i, 3) == kTriple) {
            state_ = State::Triple;
            i += 2;
          } else {
            state_ = State::Double;
          }
        }
        break;
      case State::Single:
        if (c == '\'') state_ = State::Normal;
        break;
      case State::Double:
        if (c == '"') state_ = State::Normal;
        break;
      case State::Triple:
        if (t.substr(i, 3) == kTriple) {
          state_ = State::Normal;
          i += 2;
        }
        break;
      case State::Comment: i = t.size(); continue;
    }
    ++i;
  }
  pos_ = std::max(i, pos_);
}

size_t comment_start(std::string_view text, const SourceLoc& loc, int base_col) {
  QuoteScanner sc;
  sc.feed(text);
  switch (sc.state()) {
    case QuoteScanner::State::Comment: return sc.comment_at();
    case QuoteScanner::State::Normal: return text.size();
    default: {
      int len = sc.state() == QuoteScanner::State::Triple ? 3 : 1;
      throw InputError(loc, "unterminated quote", col_at(base_col, sc.open_at()), len);
    }
  }
}

std::vector<Token> split_words(std::string_view text, const std::vector<int>& cols, const SourceLoc& loc) {
  auto col = [&](size_t i) { return i < cols.size() ? cols[i] : -1; };
  std::vector<Token> out;
  size_t i = 0, n = text.size();
  for (;;) {
    while (i < n && is_blank(text[i])) ++i;
    if (i >= n) break;
    Token t;
    size_t start = i, content, stop, next;
    size_t qlen = 0;
    if (text.substr(i, 3) == kTriple) qlen = 3;
    else if (text[i] == '"' || text[i] == '\'') qlen = 1;
    if (qlen) {
      content = i + qlen;
      stop = qlen == 3 ? text.find(kTriple, content) : text.find(text[i], content);
      if (stop == std::string_view::npos) throw InputError(loc, "unterminated quote", col(start), static_cast<int>(qlen));
      next = stop + qlen;
      if (next < n && !is_blank(text[next]))
        throw InputError(loc, "a closing quote must be followed by a blank (or end the line)", col(next), 1);
      t.quoted = true;
    } else {
      content = i;
      stop = i;
      while (stop < n && !is_blank(text[stop])) ++stop;
      next = stop;
    }
    t.text = std::string(text.substr(content, stop - content));
    if (stop > content) t.col = col(content);
    else t.col = col(start) >= 0 ? col(start) + static_cast<int>(qlen) : -1;
    out.push_back(std::move(t));
    i = next;
  }
  return out;
}

void check_line_bytes(std::string_view text, const std::string& file, int line) {
  if (text.size() > kMaxLineLength)
    throw InputError(SourceLoc{file, line, std::string(text.substr(0, 200))},
                     fmt::format("line too long ({} characters; the limit is {})", text.size(), kMaxLineLength));
  for (size_t i = 0; i < text.size();) {
    size_t k = utf8_length(text, i);
    if (k == 0)
      throw InputError(SourceLoc{file, line, std::string(text)},
                       fmt::format("invalid byte 0x{:02x} (deck files must be UTF-8 text)",
                                   static_cast<unsigned char>(text[i])),
                       static_cast<int>(i), 1);
    i += k;
  }
}

}  // namespace cleave::deck
