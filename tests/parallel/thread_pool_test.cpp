#include "sensornet/parallel/thread_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <thread>
#include <vector>

namespace sensornet::parallel {
namespace {

TEST(ThreadPool, RunsEveryIndexOnceForAnyThreadCount) {
  for (const unsigned threads : {1U, 2U, 3U, 8U, 0U}) {
    ThreadPool pool(threads);
    EXPECT_GE(pool.threads(), 1U);
    if (threads != 0) {
      EXPECT_EQ(pool.threads(), threads);
    }
    for (const std::size_t n :
         {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{1000}}) {
      std::vector<std::atomic<int>> hits(n);
      pool.run(n, [&](std::size_t i) { ++hits[i]; });
      for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(hits[i].load(), 1) << "n " << n << " i " << i;
    }
  }
}

TEST(ThreadPool, ResultsDoNotDependOnTheThreadCount) {
  auto run = [](unsigned threads) {
    ThreadPool pool(threads);
    std::vector<double> out(257);
    for (int round = 0; round < 20; ++round)
      parallel_for(pool, out.size(), [&](std::size_t i) {
        double v = static_cast<double>(i);
        for (int k = 0; k < 100; ++k) v = v * 1.0000001 + 0.5 / (1.0 + static_cast<double>(k));
        out[i] += v;
      });
    return out;
  };
  const std::vector<double> one = run(1);
  for (const unsigned threads : {2U, 4U, 0U}) EXPECT_EQ(run(threads), one);
}

TEST(ThreadPool, UsesSeveralThreads) {
  ThreadPool pool(2);
  std::atomic<int> inside{0};
  std::atomic<bool> overlapped{false};
  // Each index waits (bounded) for the other: with 2 threads they overlap.
  pool.run(2, [&](std::size_t) {
    ++inside;
    for (int k = 0; k < 2000 && inside.load() < 2; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (inside.load() == 2) overlapped = true;
  });
  EXPECT_TRUE(overlapped.load());
}

TEST(ThreadPool, NestedAndConcurrentRunsRunInline) {
  ThreadPool pool(3);
  std::atomic<int> total{0};
  // A run() inside a job runs on the job's thread instead of deadlocking.
  pool.run(4, [&](std::size_t) { pool.run(5, [&](std::size_t) { ++total; }); });
  EXPECT_EQ(total.load(), 20);
  // Runs from several threads at once: each completes all of its indices.
  total = 0;
  std::vector<std::thread> callers;
  for (int c = 0; c < 4; ++c)
    callers.emplace_back([&] { pool.run(100, [&](std::size_t) { ++total; }); });
  for (std::thread& t : callers) t.join();
  EXPECT_EQ(total.load(), 400);
}

}  // namespace
}  // namespace sensornet::parallel
