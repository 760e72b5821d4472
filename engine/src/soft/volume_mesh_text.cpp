// volume_mesh_text.cpp: the token cursor the volume-mesh readers share.
#include "volume_mesh_text.hpp"

#include <charconv>
#include <cmath>

namespace hapto::engine::volume_mesh {

namespace {

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

}  // namespace

TextCursor::TextCursor(std::string file, std::string text)
    : file_(std::move(file)), text_(std::move(text)) {}

void TextCursor::skip_blanks(bool across_lines) {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (blank(c)) {
      ++pos_;
    } else if (c == '#' && comments_) {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else if (c == '\n' && across_lines) {
      ++pos_;
      ++line_;
      line_start_ = pos_;
    } else {
      return;
    }
  }
}

Token TextCursor::next() {
  skip_blanks(true);
  Token t;
  t.line = line_;
  t.column = static_cast<int>(pos_ - line_start_) + 1;
  const std::size_t start = pos_;
  while (pos_ < text_.size() && !blank(text_[pos_]) && text_[pos_] != '\n') ++pos_;
  t.text = std::string_view(text_).substr(start, pos_ - start);
  return t;
}

Token TextCursor::next(const char* field) {
  const Token t = next();
  if (t.text.empty()) fail(t, field, "the file ends where this was expected");
  return t;
}

Token TextCursor::next_on_line() {
  skip_blanks(false);
  if (pos_ >= text_.size() || text_[pos_] == '\n') {
    Token t;
    t.line = line_;
    t.column = static_cast<int>(pos_ - line_start_) + 1;
    return t;
  }
  return next();
}

void TextCursor::skip_line() {
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  if (pos_ < text_.size()) {
    ++pos_;
    ++line_;
    line_start_ = pos_;
  }
}

bool TextCursor::at_end() {
  skip_blanks(true);
  return pos_ >= text_.size();
}

long long TextCursor::integer(const Token& t, const char* field) const {
  long long v = 0;
  const char* end = t.text.data() + t.text.size();
  const char* begin = t.text.size() > 1 && t.text[0] == '+' ? t.text.data() + 1 : t.text.data();
  const auto r = std::from_chars(begin, end, v);
  if (t.text.empty() || r.ec != std::errc() || r.ptr != end) {
    fail(t, field, "'" + std::string(t.text) + "' is not a whole number");
  }
  return v;
}

long long TextCursor::integer(const char* field) { return integer(next(field), field); }

double TextCursor::real(const Token& t, const char* field) const {
  double v = 0.0;
  const char* end = t.text.data() + t.text.size();
  const char* begin = t.text.size() > 1 && t.text[0] == '+' ? t.text.data() + 1 : t.text.data();
  const auto r = std::from_chars(begin, end, v);
  if (t.text.empty() || r.ec != std::errc() || r.ptr != end) {
    fail(t, field, "'" + std::string(t.text) + "' is not a number");
  }
  if (!std::isfinite(v)) fail(t, field, "is not finite");
  return v;
}

double TextCursor::real(const char* field) { return real(next(field), field); }

void TextCursor::expect(std::string_view word, const char* field) {
  const Token t = next(field);
  if (t.text != word) {
    fail(t, field, "expected '" + std::string(word) + "', found '" + std::string(t.text) + "'");
  }
}

void TextCursor::fail(const Token& t, const std::string& field, const std::string& what) const {
  throw InputError(file_, t.line, t.column, field, what);
}

void TextCursor::fail_here(const std::string& field, const std::string& what) {
  const Token t = next_on_line();
  fail(t, field, what);
}

}  // namespace hapto::engine::volume_mesh
