// DeviceBuffer<T>: an owning, checked cudaMalloc'd array (no managed memory, no implicit copies).
#pragma once

#include "cuda_check.hpp"

#include <cstddef>
#include <utility>
#include <vector>

namespace pstac::cuda {

template <class T> class DeviceBuffer {
public:
  DeviceBuffer() = default;
  explicit DeviceBuffer(std::size_t n) { resize(n); }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  DeviceBuffer(DeviceBuffer&& o) noexcept { swap(o); }
  DeviceBuffer& operator=(DeviceBuffer&& o) noexcept {
    swap(o);
    return *this;
  }
  ~DeviceBuffer() {
    if (p_) cudaFree(p_); // no throw from a destructor; a failed free is reported by the next call
  }

  // Discards the contents when the capacity must grow (callers refill after resizing).
  void resize(std::size_t n) {
    if (n > cap_) {
      if (p_) PSTAC_CUDA_CHECK(cudaFree(p_));
      p_ = nullptr;
      PSTAC_CUDA_CHECK(cudaMalloc(&p_, sizeof(T) * (n > 0 ? n : 1)));
      cap_ = n;
    }
    n_ = n;
  }
  void upload(const std::vector<T>& h) {
    resize(h.size());
    if (!h.empty())
      PSTAC_CUDA_CHECK(cudaMemcpy(p_, h.data(), sizeof(T) * h.size(), cudaMemcpyHostToDevice));
  }
  void download(std::vector<T>& h) const {
    h.resize(n_);
    if (n_ > 0) PSTAC_CUDA_CHECK(cudaMemcpy(h.data(), p_, sizeof(T) * n_, cudaMemcpyDeviceToHost));
  }
  std::vector<T> to_host() const {
    std::vector<T> h;
    download(h);
    return h;
  }
  void zero() {
    if (n_ > 0) PSTAC_CUDA_CHECK(cudaMemset(p_, 0, sizeof(T) * n_));
  }
  void swap(DeviceBuffer& o) noexcept {
    std::swap(p_, o.p_);
    std::swap(n_, o.n_);
    std::swap(cap_, o.cap_);
  }

  T* data() { return p_; }
  const T* data() const { return p_; }
  std::size_t size() const { return n_; }

private:
  T* p_ = nullptr;
  std::size_t n_ = 0, cap_ = 0;
};

} // namespace pstac::cuda
