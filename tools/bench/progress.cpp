#include "tools/bench/progress.hpp"

namespace ambidex::bench {

void ProgressBar::Update(std::size_t done, const std::string& label) {
  if (!enabled_ || finished_ || total_ == 0) return;
  const std::size_t step = total_ / 100 + 1;
  if (last_drawn_ != static_cast<std::size_t>(-1) && done < total_ && done - last_drawn_ < step) {
    return;
  }
  last_drawn_ = done;
  constexpr int kWidth = 40;
  const int filled = static_cast<int>(kWidth * done / total_);
  std::fputc('\r', out_);
  std::fputc('[', out_);
  for (int i = 0; i < kWidth; ++i)
    std::fputc(i < filled ? '=' : (i == filled ? '>' : ' '), out_);
  std::fprintf(out_, "] %zu/%zu %-24s", done, total_, label.c_str());
  std::fflush(out_);
}

void ProgressBar::Finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  if (last_drawn_ != static_cast<std::size_t>(-1)) {
    std::fputc('\n', out_);
    std::fflush(out_);
  }
}

}  // namespace ambidex::bench
