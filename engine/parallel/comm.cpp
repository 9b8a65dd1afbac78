#include "engine/parallel/comm.h"

#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace brisance::parallel {

namespace {
constexpr int kFailureTag = 32767;  // MPI guarantees tags up to at least 32767
constexpr int kRoundTags = 32000;
constexpr std::size_t kFailureBytes = 2048;
constexpr std::size_t kChunkBytes = std::size_t{1} << 30;  // MPI counts are ints

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int n = 0;
  MPI_Error_string(rc, text, &n);
  throw RunError(std::string("MPI ") + what + " failed: " + std::string(text, n));
}

int as_int(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw RunError("MPI message of " + std::to_string(n) + " bytes exceeds the int count limit");
  return static_cast<int>(n);
}
}  // namespace

Comm::Comm() {
  check(MPI_Comm_dup(MPI_COMM_WORLD, &comm_), "Comm_dup");
  // Errors come back as codes (check() throws), not as an abort inside the library.
  MPI_Comm_set_errhandler(comm_, MPI_ERRORS_RETURN);
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  post_failure_receive();
}

Comm::~Comm() {
  if (failure_request_ != MPI_REQUEST_NULL) {
    MPI_Cancel(&failure_request_);
    MPI_Request_free(&failure_request_);
  }
  if (comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
}

void Comm::post_failure_receive() {
  if (rank_ != 0) return;
  failure_buffer_.assign(kFailureBytes, '\0');
  check(MPI_Irecv(failure_buffer_.data(), static_cast<int>(kFailureBytes), MPI_CHAR, MPI_ANY_SOURCE,
                  kFailureTag, comm_, &failure_request_),
        "Irecv");
}

void Comm::wait_all(std::vector<MPI_Request>& requests) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int polls = 0;; ++polls) {
    int done = 0;
    check(
        MPI_Testall(static_cast<int>(requests.size()), requests.data(), &done, MPI_STATUSES_IGNORE),
        "Testall");
    if (done) break;
    if (rank_ == 0 && failure_request_ != MPI_REQUEST_NULL) {
      int got = 0;
      MPI_Status st;
      MPI_Test(&failure_request_, &got, &st);
      if (got) {
        int n = 0;
        MPI_Get_count(&st, MPI_CHAR, &n);
        failure_request_ = MPI_REQUEST_NULL;
        throw RankFailure(st.MPI_SOURCE, std::string(failure_buffer_.data(), n));
      }
    }
    // Leave the core to another process when one waits (ranks may outnumber cores).
    if (polls > 64) sched_yield();
  }
  stats_.wait_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Comm::sum_in_place(std::span<std::int64_t> values) {
  std::vector<MPI_Request> r(1);
  check(MPI_Iallreduce(MPI_IN_PLACE, values.data(), as_int(values.size()), MPI_INT64_T, MPI_SUM,
                       comm_, r.data()),
        "Iallreduce");
  ++stats_.collectives;
  wait_all(r);
}

double Comm::max(double local) {
  double out = local;
  std::vector<MPI_Request> r(1);
  check(MPI_Iallreduce(&local, &out, 1, MPI_DOUBLE, MPI_MAX, comm_, r.data()), "Iallreduce");
  ++stats_.collectives;
  wait_all(r);
  return out;
}

bool Comm::all(bool local) {
  int in = local ? 1 : 0, out = 0;
  std::vector<MPI_Request> r(1);
  check(MPI_Iallreduce(&in, &out, 1, MPI_INT, MPI_MIN, comm_, r.data()), "Iallreduce");
  ++stats_.collectives;
  wait_all(r);
  return out != 0;
}

std::vector<std::byte> Comm::all_gather(std::span<const std::byte> local) {
  std::vector<std::byte> out(local.size() * size_);
  std::vector<MPI_Request> r(1);
  check(MPI_Iallgather(local.data(), as_int(local.size()), MPI_BYTE, out.data(),
                       as_int(local.size()), MPI_BYTE, comm_, r.data()),
        "Iallgather");
  ++stats_.collectives;
  wait_all(r);
  return out;
}

std::vector<int> Comm::all_to_all(const std::vector<int>& send) {
  std::vector<int> out(size_);
  std::vector<MPI_Request> r(1);
  check(MPI_Ialltoall(send.data(), 1, MPI_INT, out.data(), 1, MPI_INT, comm_, r.data()),
        "Ialltoall");
  ++stats_.collectives;
  wait_all(r);
  return out;
}

std::vector<std::byte> Comm::gather_to_root(std::span<const std::byte> local,
                                            std::vector<std::size_t>* sizes_out) {
  const std::uint64_t n = local.size();
  std::vector<std::uint64_t> sizes(rank_ == 0 ? size_ : 0);
  {
    std::vector<MPI_Request> r(1);
    check(MPI_Igather(&n, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, 0, comm_, r.data()),
          "Igather");
    ++stats_.collectives;
    wait_all(r);
  }
  const int tag = tag_;
  tag_ = (tag_ + 1) % kRoundTags;
  std::vector<std::byte> out;
  std::vector<MPI_Request> r;
  if (rank_ == 0) {
    std::size_t total = 0;
    for (auto s : sizes) total += s;
    out.resize(total);
    std::memcpy(out.data(), local.data(), local.size());
    std::size_t at = sizes[0];
    for (int q = 1; q < size_; ++q) {
      for (std::size_t c = 0; c < sizes[q]; c += kChunkBytes) {
        r.emplace_back();
        check(MPI_Irecv(out.data() + at + c, as_int(std::min(kChunkBytes, sizes[q] - c)), MPI_BYTE,
                        q, tag, comm_, &r.back()),
              "Irecv");
      }
      at += sizes[q];
    }
    if (sizes_out) sizes_out->assign(sizes.begin(), sizes.end());
  } else {
    for (std::size_t c = 0; c < local.size(); c += kChunkBytes) {
      r.emplace_back();
      check(MPI_Isend(local.data() + c, as_int(std::min(kChunkBytes, local.size() - c)), MPI_BYTE,
                      0, tag, comm_, &r.back()),
            "Isend");
      ++stats_.messages;
    }
    stats_.bytes += local.size();
  }
  wait_all(r);
  return out;
}

std::vector<std::vector<std::byte>> Comm::exchange(
    const std::vector<int>& peers, const std::vector<std::vector<std::byte>>& send) {
  const std::size_t np = peers.size();
  std::vector<std::uint64_t> send_n(np), recv_n(np);
  for (std::size_t k = 0; k < np; ++k) send_n[k] = send[k].size();
  {
    const int tag = tag_;
    tag_ = (tag_ + 1) % kRoundTags;
    std::vector<MPI_Request> r(2 * np);
    for (std::size_t k = 0; k < np; ++k) {
      check(MPI_Irecv(&recv_n[k], 1, MPI_UINT64_T, peers[k], tag, comm_, &r[2 * k]), "Irecv");
      check(MPI_Isend(&send_n[k], 1, MPI_UINT64_T, peers[k], tag, comm_, &r[2 * k + 1]), "Isend");
      ++stats_.messages;
      stats_.bytes += sizeof(std::uint64_t);
    }
    wait_all(r);
  }
  std::vector<std::vector<std::byte>> recv(np);
  std::vector<std::span<const std::byte>> s(np);
  std::vector<std::span<std::byte>> v(np);
  for (std::size_t k = 0; k < np; ++k) {
    recv[k].resize(recv_n[k]);
    s[k] = send[k];
    v[k] = recv[k];
  }
  exchange_sized(peers, s, v);
  return recv;
}

void Comm::exchange_sized(const std::vector<int>& peers,
                          const std::vector<std::span<const std::byte>>& send,
                          const std::vector<std::span<std::byte>>& recv) {
  const int tag = tag_;
  tag_ = (tag_ + 1) % kRoundTags;
  std::vector<MPI_Request> r;
  r.reserve(2 * peers.size());
  for (std::size_t k = 0; k < peers.size(); ++k) {
    for (std::size_t c = 0; c < recv[k].size(); c += kChunkBytes) {
      r.emplace_back();
      check(MPI_Irecv(recv[k].data() + c, as_int(std::min(kChunkBytes, recv[k].size() - c)),
                      MPI_BYTE, peers[k], tag, comm_, &r.back()),
            "Irecv");
    }
  }
  for (std::size_t k = 0; k < peers.size(); ++k) {
    // An empty message still goes: the receiver cannot tell "nothing" from "not yet".
    std::size_t c = 0;
    do {
      r.emplace_back();
      const std::size_t n = std::min(kChunkBytes, send[k].size() - c);
      check(MPI_Isend(send[k].data() + c, as_int(n), MPI_BYTE, peers[k], tag, comm_, &r.back()),
            "Isend");
      ++stats_.messages;
      stats_.bytes += n;
      c += kChunkBytes;
    } while (c < send[k].size());
  }
  // Receives of empty messages: one zero-byte receive per empty buffer.
  std::vector<char> sink(peers.size());
  for (std::size_t k = 0; k < peers.size(); ++k)
    if (recv[k].empty()) {
      r.emplace_back();
      check(MPI_Irecv(&sink[k], 0, MPI_BYTE, peers[k], tag, comm_, &r.back()), "Irecv");
    }
  wait_all(r);
}

void Comm::report_failure(const std::string& reason) {
  if (rank_ == 0) return;
  const std::string text = reason.substr(0, kFailureBytes);
  // Small enough to go eagerly: returns without rank 0 having to receive it yet.
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kFailureTag, comm_);
}

void Comm::abort(int exit_code) {
  MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::abort();
}

MpiSession::MpiSession() {
  if (!launched_by_mpirun() || active()) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
}

MpiSession::~MpiSession() {
  if (active()) MPI_Finalize();
}

bool MpiSession::launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

bool MpiSession::active() {
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  return init && !fin;
}

}  // namespace brisance::parallel
