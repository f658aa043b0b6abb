#include "core/bounded_queue.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace amaius {
namespace {

TEST(BoundedQueue, PopsInPushOrder) {
  BoundedQueue<int> queue(4);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(queue.Push(i));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(queue.Pop(), i);
}

TEST(BoundedQueue, DropOldestKeepsTheLatest) {
  BoundedQueue<int> queue(2);
  EXPECT_FALSE(queue.PushDropOldest(1));
  EXPECT_FALSE(queue.PushDropOldest(2));
  EXPECT_TRUE(queue.PushDropOldest(3));
  EXPECT_EQ(queue.Pop(), 2);
  EXPECT_EQ(queue.Pop(), 3);
}

TEST(BoundedQueue, CloseDrainsThenEnds) {
  BoundedQueue<int> queue(2);
  queue.Push(7);
  queue.Close();
  EXPECT_FALSE(queue.Push(8));
  EXPECT_EQ(queue.Pop(), 7);
  EXPECT_EQ(queue.Pop(), std::nullopt);
}

TEST(BoundedQueue, ProducerBlocksUntilConsumerMakesRoom) {
  BoundedQueue<int> queue(1);
  constexpr int kCount = 1000;
  std::thread producer([&] {
    for (int i = 0; i < kCount; ++i) queue.Push(i);
    queue.Close();
  });
  std::vector<int> received;
  while (auto value = queue.Pop()) {
    EXPECT_LE(queue.Size(), queue.Capacity());
    received.push_back(*value);
  }
  producer.join();
  ASSERT_EQ(received.size(), static_cast<size_t>(kCount));
  for (int i = 0; i < kCount; ++i) EXPECT_EQ(received[i], i);
}

}  // namespace
}  // namespace amaius
