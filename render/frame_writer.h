// Encodes and writes frames off the render thread: a bounded queue feeding
// one or more PNG encoder threads. Submit blocks while the queue is full, so
// memory stays bounded when encoding is slower than drawing.
#ifndef FATHOM_RENDER_FRAME_WRITER_H_
#define FATHOM_RENDER_FRAME_WRITER_H_

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/png_io.h"

namespace fathom::render {

class FrameWriter {
 public:
  FrameWriter(int threads, size_t max_queued, const PngOptions& png = {});
  ~FrameWriter();  // waits for the queue; errors are dropped (call Finish to see them)
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  // A buffer of `bytes`, recycled from frames already written when possible.
  std::vector<uint8_t> Buffer(size_t bytes);
  // Queues width x height RGBA pixels, rows bottom-up, to be written as a PNG
  // at `path`. Rethrows the first writer failure (e.g. a full disk).
  void Submit(std::string path, int width, int height, std::vector<uint8_t> rgba);
  // Waits for every queued frame; rethrows the first failure.
  void Finish();

  double encode_seconds() const;  // PNG encoding and writing, summed over the threads
  double blocked_seconds() const;  // time Submit waited for room in the queue
  size_t written() const;

 private:
  struct Job {
    std::string path;
    int width, height;
    std::vector<uint8_t> rgba;
  };
  void Work();
  void RethrowLocked();

  PngOptions png_;
  size_t max_queued_;
  mutable std::mutex mu_;
  std::condition_variable has_job_, has_room_;
  std::deque<Job> queue_;
  std::vector<std::vector<uint8_t>> free_;
  int busy_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
  double encode_s_ = 0, blocked_s_ = 0;
  size_t written_ = 0;
  std::vector<std::thread> threads_;
};

}  // namespace fathom::render

#endif  // FATHOM_RENDER_FRAME_WRITER_H_
