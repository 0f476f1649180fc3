#include "fake_board.hpp"

#include <cstring>

FakeBoard& board() {
  static FakeBoard instance;
  return instance;
}

extern "C" {

void mbot_board_read_encoders(int32_t* left_ticks, int32_t* right_ticks) {
  *left_ticks = board().left.raw_ticks();
  *right_ticks = board().right.raw_ticks();
}

bool mbot_board_read_imu(mbot_board_imu_t* sample) {
  if (!board().imu_ok) return false;
  *sample = board().imu;
  return true;
}

void mbot_board_set_duty(float left, float right) {
  board().left_duty = left;
  board().right_duty = right;
}

bool mbot_board_storage_read(uint16_t addr, uint8_t* out, size_t n) {
  if (!board().storage_ok || addr + n > board().storage.size()) return false;
  std::memcpy(out, board().storage.data() + addr, n);
  return true;
}

bool mbot_board_storage_write(uint16_t addr, const uint8_t* data, size_t n) {
  if (!board().storage_ok || addr + n > board().storage.size()) return false;
  std::memcpy(board().storage.data() + addr, data, n);
  return true;
}

bool mbot_board_link_send(const uint8_t* bytes, size_t n) {
  board().link.insert(board().link.end(), bytes, bytes + n);
  return true;
}

}  // extern "C"
