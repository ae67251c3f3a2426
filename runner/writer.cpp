#include "runner/writer.hpp"

namespace granstudy::runner {

Writer::Writer(const std::string& db_path, db::Journal journal) : path_(db_path), journal_(journal) {
  std::promise<void> opened;
  auto ready = opened.get_future();
  thread_ = std::thread([this, &opened] { loop(opened); });
  try {
    ready.get();  // rethrows if the database could not be opened
  } catch (...) {
    thread_.join();
    throw;
  }
}

Writer::~Writer() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void Writer::push(std::function<void(db::Database&)> fn) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    queue_.push_back(std::move(fn));
  }
  cv_.notify_one();
}

void Writer::loop(std::promise<void>& opened) {
  std::unique_ptr<db::Database> db;
  try {
    db = std::make_unique<db::Database>(path_, db::OpenMode::read_write, journal_);
    opened.set_value();
  } catch (...) {
    opened.set_exception(std::current_exception());
    return;
  }
  while (true) {
    std::function<void(db::Database&)> fn;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and everything submitted is done
      fn = std::move(queue_.front());
      queue_.pop_front();
    }
    fn(*db);
  }
}

}  // namespace granstudy::runner
