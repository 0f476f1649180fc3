// The host tests' implementation of the firmware's board seam (mbot_app/board.h): two simulated
// wheels with encoders, an IMU sample, 512 bytes of storage, and a log of every frame sent.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "mbot_app/board.h"
#include "wheel_model.hpp"

struct FakeBoard {
  WheelModel left, right;
  float left_duty = 0.0f, right_duty = 0.0f;
  bool imu_ok = true;
  mbot_board_imu_t imu{{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 9.80665f}, 25.0f};
  std::array<uint8_t, 512> storage{};
  bool storage_ok = true;
  std::vector<uint8_t> link;  // every byte sent, in order

  FakeBoard() { storage.fill(0xFF); }  // a new FRAM reads as erased
  void advance(float dt_s) {
    left.step(left_duty, dt_s);
    right.step(right_duty, dt_s);
  }
};

// The one board the seam functions act on; tests reset it with `board() = FakeBoard{}`.
FakeBoard& board();
