#include "render/frame_writer.h"

#include <chrono>

namespace fathom::render {

FrameWriter::FrameWriter(int threads, size_t max_queued, const PngOptions& png)
    : png_(png), max_queued_(max_queued < 1 ? 1 : max_queued) {
  for (int i = 0; i < (threads < 1 ? 1 : threads); ++i) threads_.emplace_back([this] { Work(); });
}

FrameWriter::~FrameWriter() {
  {
    std::unique_lock<std::mutex> lock(mu_);
    stop_ = true;
  }
  has_job_.notify_all();
  for (std::thread& t : threads_) t.join();
}

std::vector<uint8_t> FrameWriter::Buffer(size_t bytes) {
  std::unique_lock<std::mutex> lock(mu_);
  while (!free_.empty()) {
    std::vector<uint8_t> b = std::move(free_.back());
    free_.pop_back();
    if (b.size() == bytes) return b;
  }
  lock.unlock();
  return std::vector<uint8_t>(bytes);
}

void FrameWriter::RethrowLocked() {
  if (error_) std::rethrow_exception(error_);
}

void FrameWriter::Submit(std::string path, int width, int height, std::vector<uint8_t> rgba) {
  std::unique_lock<std::mutex> lock(mu_);
  RethrowLocked();
  const auto t0 = std::chrono::steady_clock::now();
  has_room_.wait(lock, [&] { return queue_.size() < max_queued_ || error_; });
  blocked_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RethrowLocked();
  queue_.push_back(Job{std::move(path), width, height, std::move(rgba)});
  lock.unlock();
  has_job_.notify_one();
}

void FrameWriter::Finish() {
  std::unique_lock<std::mutex> lock(mu_);
  has_room_.wait(lock, [&] { return (queue_.empty() && busy_ == 0) || error_; });
  RethrowLocked();
}

void FrameWriter::Work() {
  for (;;) {
    std::unique_lock<std::mutex> lock(mu_);
    has_job_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, nothing left
    Job job = std::move(queue_.front());
    queue_.pop_front();
    ++busy_;
    const bool skip = static_cast<bool>(error_);
    lock.unlock();
    std::exception_ptr err;
    const auto t0 = std::chrono::steady_clock::now();
    if (!skip) {
      try {
        WritePng(job.path, job.width, job.height, job.rgba.data(), true, png_);
      } catch (...) {
        err = std::current_exception();
      }
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    lock.lock();
    --busy_;
    encode_s_ += dt;
    if (err && !error_) error_ = err;
    if (!err && !skip) ++written_;
    if (free_.size() < max_queued_ + 2) free_.push_back(std::move(job.rgba));
    lock.unlock();
    has_room_.notify_all();
  }
}

double FrameWriter::encode_seconds() const {
  std::lock_guard<std::mutex> lock(mu_);
  return encode_s_;
}
double FrameWriter::blocked_seconds() const {
  std::lock_guard<std::mutex> lock(mu_);
  return blocked_s_;
}
size_t FrameWriter::written() const {
  std::lock_guard<std::mutex> lock(mu_);
  return written_;
}

}  // namespace fathom::render
