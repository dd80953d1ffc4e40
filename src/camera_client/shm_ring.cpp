#include "camera_client/shm_ring.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hilsim::camera {
namespace {

constexpr std::uint32_t kRingMagic = 0x52435348;
constexpr std::uint16_t kRingVersion = 1;
constexpr std::size_t kRingHeader = 64;

struct RingHeader {
  std::uint32_t magic;
  std::uint16_t version;
  std::uint16_t slots;
  std::uint32_t slot_bytes;
  std::uint32_t reserved;
  std::atomic<std::uint64_t> count;
};
static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "the ring's counters must be address-free atomics");

std::atomic<std::uint64_t>* slot_seq(void* base, std::size_t slot_bytes, std::uint64_t i) {
  auto* p = static_cast<std::uint8_t*>(base) + kRingHeader + i * (8 + slot_bytes);
  return reinterpret_cast<std::atomic<std::uint64_t>*>(p);
}
// the (device, inode) NAME refers to now; false when it is gone
bool shm_identity(const std::string& name, std::uint64_t& dev, std::uint64_t& ino) {
  const int fd = shm_open(name.c_str(), O_RDONLY, 0);
  if (fd < 0) return false;
  struct stat st {};
  const bool ok = fstat(fd, &st) == 0;
  close(fd);
  dev = static_cast<std::uint64_t>(st.st_dev);
  ino = static_cast<std::uint64_t>(st.st_ino);
  return ok;
}

std::uint8_t* slot_data(void* base, std::size_t slot_bytes, std::uint64_t i) {
  return static_cast<std::uint8_t*>(base) + kRingHeader + i * (8 + slot_bytes) + 8;
}

}  // namespace

ShmFrameWriter::ShmFrameWriter(const std::string& name, std::size_t max_payload, int slots)
    : name_(name[0] == '/' ? name : "/" + name), slot_bytes_(kFrameHeaderSize + max_payload), slots_(slots) {
  slot_bytes_ = (slot_bytes_ + 7) & ~std::size_t{7};
  size_ = kRingHeader + static_cast<std::size_t>(slots_) * (8 + slot_bytes_);
  shm_unlink(name_.c_str());
  const int fd = shm_open(name_.c_str(), O_CREAT | O_RDWR | O_EXCL, 0644);
  if (fd < 0) throw std::runtime_error("camera: cannot create shared memory " + name_ + ": " + std::strerror(errno));
  if (ftruncate(fd, static_cast<off_t>(size_)) != 0) {
    const int e = errno;
    close(fd);
    shm_unlink(name_.c_str());
    throw std::runtime_error("camera: cannot size shared memory " + name_ + ": " + std::strerror(e));
  }
  struct stat st {};
  fstat(fd, &st);
  dev_ = static_cast<std::uint64_t>(st.st_dev);
  ino_ = static_cast<std::uint64_t>(st.st_ino);
  base_ = mmap(nullptr, size_, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (base_ == MAP_FAILED) {
    base_ = nullptr;
    shm_unlink(name_.c_str());
    throw std::runtime_error("camera: cannot map shared memory " + name_);
  }
  auto* h = new (base_) RingHeader{};
  for (int i = 0; i < slots_; ++i)
    new (slot_seq(base_, slot_bytes_, static_cast<std::uint64_t>(i))) std::atomic<std::uint64_t>(0);
  h->slots = static_cast<std::uint16_t>(slots_);
  h->slot_bytes = static_cast<std::uint32_t>(slot_bytes_);
  h->version = kRingVersion;
  h->count.store(0, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  h->magic = kRingMagic;  // last: a reader that sees the magic sees a ready ring
}

ShmFrameWriter::~ShmFrameWriter() {
  if (base_) munmap(base_, size_);
  std::uint64_t dev = 0, ino = 0;
  if (shm_identity(name_, dev, ino) && dev == dev_ && ino == ino_) shm_unlink(name_.c_str());
}

std::uint64_t ShmFrameWriter::frames() const {
  return static_cast<const RingHeader*>(base_)->count.load(std::memory_order_acquire);
}

bool ShmFrameWriter::write(const FrameHeader& header, const std::uint8_t* payload) {
  if (kFrameHeaderSize + header.payload_bytes > slot_bytes_) return false;
  auto* h = static_cast<RingHeader*>(base_);
  const std::uint64_t n = h->count.load(std::memory_order_relaxed);
  const std::uint64_t slot = n % static_cast<std::uint64_t>(slots_);
  std::atomic<std::uint64_t>* seq = slot_seq(base_, slot_bytes_, slot);
  seq->store(2 * n + 1, std::memory_order_relaxed);  // odd: being written
  std::atomic_thread_fence(std::memory_order_release);
  std::uint8_t* d = slot_data(base_, slot_bytes_, slot);
  encode_header(header, d);
  std::memcpy(d + kFrameHeaderSize, payload, header.payload_bytes);
  seq->store(2 * n + 2, std::memory_order_release);
  h->count.store(n + 1, std::memory_order_release);
  return true;
}

ShmFrameReader::ShmFrameReader(const std::string& name) : name_(name[0] == '/' ? name : "/" + name) {
  const std::string& n = name_;
  const int fd = shm_open(n.c_str(), O_RDONLY, 0);
  if (fd < 0)
    throw std::runtime_error("camera: no shared memory " + n +
                             " (is hilsim running with that camera?): " + std::strerror(errno));
  struct stat st {};
  fstat(fd, &st);
  dev_ = static_cast<std::uint64_t>(st.st_dev);
  ino_ = static_cast<std::uint64_t>(st.st_ino);
  size_ = static_cast<std::size_t>(st.st_size);
  base_ = size_ >= kRingHeader ? mmap(nullptr, size_, PROT_READ, MAP_SHARED, fd, 0) : MAP_FAILED;
  close(fd);
  if (base_ == MAP_FAILED) {
    base_ = nullptr;
    throw std::runtime_error("camera: cannot map shared memory " + n);
  }
  const auto* h = static_cast<const RingHeader*>(base_);
  if (h->magic != kRingMagic || h->version != kRingVersion)
    throw std::runtime_error("camera: " + n + " is not a hilsim camera ring (version " + std::to_string(h->version) +
                             ")");
  slots_ = h->slots;
  slot_bytes_ = h->slot_bytes;
  if (kRingHeader + static_cast<std::size_t>(slots_) * (8 + slot_bytes_) > size_)
    throw std::runtime_error("camera: " + n + " is smaller than its header says");
}

ShmFrameReader::~ShmFrameReader() {
  if (base_) munmap(base_, size_);
}

bool ShmFrameReader::replaced() const {
  std::uint64_t dev = 0, ino = 0;
  return !shm_identity(name_, dev, ino) || dev != dev_ || ino != ino_;
}

bool ShmFrameReader::read_newest(FrameHeader& header, std::vector<std::uint8_t>& payload) {
  const auto* h = static_cast<const RingHeader*>(base_);
  const std::uint64_t count = h->count.load(std::memory_order_acquire);
  if (count == 0 || count == last_count_) return false;
  const std::uint64_t n = count - 1;
  const std::uint64_t slot = n % static_cast<std::uint64_t>(slots_);
  auto* seq = slot_seq(base_, slot_bytes_, slot);
  const std::uint64_t s0 = seq->load(std::memory_order_acquire);
  if (s0 != 2 * n + 2) {
    ++torn_;
    return false;
  }
  const std::uint8_t* d = slot_data(base_, slot_bytes_, slot);
  std::uint8_t head[kFrameHeaderSize];
  std::memcpy(head, d, kFrameHeaderSize);
  const auto hdr = decode_header(head, kFrameHeaderSize);
  if (!hdr || kFrameHeaderSize + hdr->payload_bytes > slot_bytes_) {
    ++torn_;
    return false;
  }
  payload.resize(hdr->payload_bytes);
  std::memcpy(payload.data(), d + kFrameHeaderSize, hdr->payload_bytes);
  std::atomic_thread_fence(std::memory_order_acquire);
  if (seq->load(std::memory_order_relaxed) != s0) {
    ++torn_;  // the writer came round while we copied
    return false;
  }
  if (last_count_ > 0 && n > last_count_) skipped_ += n - last_count_;
  last_count_ = count;
  header = *hdr;
  return true;
}

}  // namespace hilsim::camera
