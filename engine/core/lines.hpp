#pragma once
// The lines of a text file, numbered as error messages give them (FILE:LINE).

#include <cstddef>
#include <string_view>

namespace olp {

/// One line of a text: its number (the first line is 1) and its characters without the line
/// break.
struct TextLine {
  int number = 0;
  std::string_view text;
};

/// The lines of a text, for a range-for: split at each LF, a CR before it dropped (CR LF files
/// read as LF files); a text that ends with a line break has no empty line after it, and an
/// empty text has no line. Every reader whose messages say FILE:LINE numbers its lines with it.
class TextLines {
 public:
  class iterator {
   public:
    using value_type = TextLine;
    using difference_type = std::ptrdiff_t;
    iterator() = default;
    iterator(std::string_view text, size_t pos) : text_(text), pos_(pos) { load(); }
    const TextLine& operator*() const { return line_; }
    const TextLine* operator->() const { return &line_; }
    iterator& operator++() {
      pos_ = next_;
      load();
      return *this;
    }
    iterator operator++(int) {
      iterator was = *this;
      ++*this;
      return was;
    }
    bool operator==(const iterator& o) const { return pos_ == o.pos_; }

   private:
    void load();
    std::string_view text_;
    size_t pos_ = std::string_view::npos;  ///< where the current line starts; npos past the last
    size_t next_ = std::string_view::npos;
    TextLine line_;
  };

  explicit TextLines(std::string_view text) : text_(text) {}
  iterator begin() const { return {text_, 0}; }
  iterator end() const { return {}; }

 private:
  std::string_view text_;
};

}  // namespace olp
