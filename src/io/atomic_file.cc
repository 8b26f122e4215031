#include "io/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <climits>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "common/errors.h"

namespace maglev {
namespace {

// The temporaries of the open AtomicFiles, for SIGINT/SIGTERM/SIGHUP: the handler unlinks them
// (unlink is async-signal-safe; the slots are fixed buffers, never freed) and re-raises the
// signal with its default action, so an interrupted command leaves no <out>.tmp.<pid>.
struct TempSlot {
  std::atomic<bool> used{false};
  char path[PATH_MAX] = {};
};
std::array<TempSlot, 32> temp_slots;
std::once_flag handlers_installed;

extern "C" void RemoveTemporariesAndReraise(int signal_number) {
  for (TempSlot& slot : temp_slots)
    if (slot.used.load()) unlink(slot.path);
  struct sigaction action {};
  action.sa_handler = SIG_DFL;
  sigemptyset(&action.sa_mask);
  sigaction(signal_number, &action, nullptr);
  raise(signal_number);
}

void InstallHandlers() {
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction previous {};
    sigaction(signal_number, nullptr, &previous);
    if (previous.sa_handler == SIG_IGN) continue;  // e.g. nohup: keep ignoring it
    struct sigaction action {};
    action.sa_handler = RemoveTemporariesAndReraise;
    sigemptyset(&action.sa_mask);
    sigaction(signal_number, &action, nullptr);
  }
}

// A slot holding `path`, or -1 if all are taken or the path is too long (then a signal may
// leave that temporary behind, as before).
int Register(const std::string& path) {
  std::call_once(handlers_installed, InstallHandlers);
  if (path.size() >= PATH_MAX) return -1;
  static std::mutex mutex;  // between threads; the handler only reads
  std::lock_guard<std::mutex> lock(mutex);
  for (size_t k = 0; k < temp_slots.size(); ++k) {
    if (temp_slots[k].used.load()) continue;
    std::memcpy(temp_slots[k].path, path.c_str(), path.size() + 1);
    temp_slots[k].used.store(true);
    return static_cast<int>(k);
  }
  return -1;
}

void Unregister(int slot) {
  if (slot >= 0) temp_slots[static_cast<size_t>(slot)].used.store(false);
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  temp_path_ = path_ + ".tmp." + std::to_string(getpid());
  slot_ = Register(temp_path_);
  out_.open(temp_path_, std::ios::out | std::ios::trunc);
  if (!out_) {
    Unregister(slot_);
    throw InputError(path_ + ": cannot open for writing");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(temp_path_.c_str());
  }
  Unregister(slot_);
}

void AtomicFile::Finish() {
  if (finished_) return;
  out_.flush();
  out_.close();
  if (!out_) throw InputError(path_ + ": write failed");
  finished_ = true;
}

void AtomicFile::Commit() {
  Finish();
  std::error_code ec;
  std::filesystem::rename(temp_path_, path_, ec);
  if (ec) throw InputError(path_ + ": cannot rename temporary file: " + ec.message());
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  file.stream() << content;
  file.Commit();
}

}  // namespace maglev
