// The SPSC record ring of dpfw's logs (firmware/programs/record_ring.hpp): order, full ring
// refuses (the producer counts the drop), wrap-around, and a producer and a consumer thread
// that lose nothing the ring accepted.
#include "firmware/programs/record_ring.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

namespace dp::programs {
namespace {

template <std::size_t S, std::size_t B>
bool push(RecordRing<S, B>& r, const std::string& text) {
  char* slot = r.begin_write();
  if (slot == nullptr) return false;
  const int n = std::snprintf(slot, B, "%s", text.c_str());
  r.commit(static_cast<std::size_t>(n));
  return true;
}

template <std::size_t S, std::size_t B>
std::string pop(RecordRing<S, B>& r) {
  std::size_t len = 0;
  const char* p = r.front(len);
  if (p == nullptr) return "<empty>";
  std::string out(p, len);
  r.pop();
  return out;
}

TEST(RecordRing, KeepsOrderRefusesWhenFullAndWraps) {
  RecordRing<4, 16> r;
  EXPECT_EQ(pop(r), "<empty>");
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(push(r, "r" + std::to_string(i)));
  EXPECT_FALSE(push(r, "r4"));  // full: refused, nothing overwritten
  EXPECT_EQ(pop(r), "r0");
  EXPECT_TRUE(push(r, "r4"));
  for (int i = 1; i <= 4; ++i) EXPECT_EQ(pop(r), "r" + std::to_string(i));
  EXPECT_EQ(pop(r), "<empty>");
  // A record longer than a slot is cut to Bytes - 1 characters.
  EXPECT_TRUE(push(r, std::string(40, 'x')));
  EXPECT_EQ(pop(r), std::string(15, 'x'));
}

TEST(RecordRing, ProducerAndConsumerThreadsLoseNothingAccepted) {
  static RecordRing<64, 32> r;
  constexpr int kRecords = 200000;
  int accepted = 0;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (int i = 0; i < kRecords; ++i) {
      if (push(r, std::to_string(i))) ++accepted;
    }
    done.store(true);
  });
  int received = 0;
  int last = -1;
  bool ordered = true;
  std::thread consumer([&] {
    for (;;) {
      const bool finished = done.load();  // read before the ring: nothing can follow it then
      std::size_t len = 0;
      const char* p = r.front(len);
      if (p == nullptr) {
        if (finished) break;
        std::this_thread::yield();
        continue;
      }
      const int v = std::stoi(std::string(p, len));
      ordered = ordered && v > last;
      last = v;
      ++received;
      r.pop();
    }
  });
  producer.join();
  consumer.join();
  EXPECT_TRUE(ordered);
  EXPECT_GT(accepted, 0);
  EXPECT_EQ(received, accepted);
}

}  // namespace
}  // namespace dp::programs
