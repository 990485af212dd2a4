#pragma once
/// @file
/// A one-line progress bar on stderr ("[=====>    ] 350/699 bookshelf_tall"), redrawn in place
/// with '\r' at most every 1 % so it costs nothing next to the measured work. Stdout stays clean
/// for --json.
#include <cstddef>
#include <cstdio>
#include <string>

namespace ambidex::bench {

/// Draws progress towards `total` on `out` (stderr by default).
class ProgressBar final {
 public:
  explicit ProgressBar(std::size_t total, std::FILE* out = stderr, bool enabled = true)
      : total_(total), out_(out), enabled_(enabled) {}
  ~ProgressBar() { Finish(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Sets the number of finished items and redraws if it moved by >= 1 % or at the end.
  void Update(std::size_t done, const std::string& label = {});
  /// Ends the line (once).
  void Finish();

 private:
  std::size_t total_;
  std::FILE* out_;
  bool enabled_;
  std::size_t last_drawn_ = static_cast<std::size_t>(-1);
  bool finished_ = false;
};

}  // namespace ambidex::bench
