// The one writer: a thread that owns the database's write connection and
// runs submitted transactions in order. Workers never touch the database.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <string>
#include <thread>

#include "db/database.hpp"

namespace granstudy::runner {

class Writer {
 public:
  explicit Writer(const std::string& db_path, db::Journal journal = db::Journal::wal);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Run fn on the writer thread; the future carries its result or exception.
  template <class F>
  auto call(F&& fn) -> std::future<decltype(fn(std::declval<db::Database&>()))> {
    using R = decltype(fn(std::declval<db::Database&>()));
    auto task = std::make_shared<std::packaged_task<R(db::Database&)>>(std::forward<F>(fn));
    auto fut = task->get_future();
    push([task](db::Database& d) { (*task)(d); });
    return fut;
  }

 private:
  void push(std::function<void(db::Database&)> fn);
  void loop(std::promise<void>& opened);

  std::string path_;
  db::Journal journal_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<void(db::Database&)>> queue_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace granstudy::runner
