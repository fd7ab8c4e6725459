#include "interrupt.h"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include <pybind11/pybind11.h>

namespace mjls::python {

namespace py = pybind11;

void RunInterruptibly(std::atomic<bool>* stop, const std::function<void()>& body, const std::function<void()>& poll) {
  constexpr std::chrono::milliseconds kPoll(50);
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  bool interrupted = false;  // a Python exception is set in this thread's state
  std::exception_ptr error, poll_error;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        body();
      } catch (...) {
        error = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mutex);
      done = true;
      finished.notify_one();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!finished.wait_for(lock, kPoll, [&] { return done; })) {
      if (interrupted || poll_error) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire acquire;
        interrupted = PyErr_CheckSignals() != 0;  // the exception stays set in this thread's state
        if (!interrupted && poll) {
          try {
            poll();
          } catch (py::error_already_set& e) {
            e.restore();
            interrupted = true;
          } catch (...) {
            poll_error = std::current_exception();
          }
        }
      }
      if (interrupted || poll_error) stop->store(true);
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  if (poll_error) std::rethrow_exception(poll_error);
  if (error) std::rethrow_exception(error);
  if (poll) poll();
}

}  // namespace mjls::python
