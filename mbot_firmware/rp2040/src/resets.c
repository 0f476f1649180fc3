#include "resets.h"

#include "regs.h"

void resets_cycle(uint32_t mask) {
  REG32_SET(RESETS_RESET) = mask;
  REG32_CLR(RESETS_RESET) = mask;
  while ((REG32(RESETS_RESET_DONE) & mask) != mask) {}
}
