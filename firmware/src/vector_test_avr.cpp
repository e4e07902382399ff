// AVR build of the protocol vector tests: runs on the ATmega328P (in simavr), reads the
// vectors from flash (vectors_data.h, generated from firmware/data/protocol-vectors.txt),
// prints the results on UART0 and stops the CPU (simavr then exits).
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <avr/sleep.h>

#include "vector_runner.h"
#include "vectors_data.h"  // const char kVectorText[] PROGMEM

namespace {

class FlashLines : public hm::LineSource {
 public:
  FlashLines() : offset_(0) {}
  bool next_line(char* line, uint16_t size) override {
    char c = static_cast<char>(pgm_read_byte(&kVectorText[offset_]));
    if (c == '\0') {
      return false;
    }
    uint16_t n = 0;
    while (c != '\0' && c != '\n') {
      if (n + 1u < size) {
        line[n++] = c;
      }
      c = static_cast<char>(pgm_read_byte(&kVectorText[++offset_]));
    }
    if (c == '\n') {
      ++offset_;
    }
    line[n] = '\0';
    return true;
  }

 private:
  uint16_t offset_;
};

class UartText : public hm::TextOutput {
 public:
  UartText() {
    UBRR0 = 34;  // with U2X: 16 MHz / (8 * 35) = 57,143 baud, 57600 -0.79 %
    UCSR0A = _BV(U2X0);
    UCSR0B = _BV(TXEN0);
    UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
  }
  void write(const char* text) override {
    while (*text != '\0') {
      loop_until_bit_is_set(UCSR0A, UDRE0);
      UDR0 = static_cast<uint8_t>(*text++);
    }
  }
  void finish() { loop_until_bit_is_set(UCSR0A, TXC0); }
};

// Stack headroom: paint the free RAM at start, find the deepest overwritten byte at end.
extern "C" char __heap_start;
const uint8_t kPaint = 0xA5;

void paint_stack() {
  char here = 0;
  for (char* p = &__heap_start; p < &here - 16; ++p) {
    *p = static_cast<char>(kPaint);
  }
}

uint16_t untouched_stack_bytes() {
  uint16_t count = 0;
  for (const char* p = &__heap_start; static_cast<uint8_t>(*p) == kPaint; ++p) {
    ++count;
  }
  return count;
}

void write_number(UartText& output, uint16_t value) {
  char digits[6];
  uint8_t n = 0;
  do {
    digits[n++] = static_cast<char>('0' + value % 10u);
    value = static_cast<uint16_t>(value / 10u);
  } while (value != 0u);
  char text[2] = {0, 0};
  while (n != 0u) {
    text[0] = digits[--n];
    output.write(text);
  }
}

}  // namespace

int main() {
  paint_stack();
  UartText output;
  FlashLines lines;
  const uint16_t failures = hm::run_vectors(lines, output);
  const uint16_t headroom = untouched_stack_bytes();
  output.write("stack headroom bytes: ");
  write_number(output, headroom);
  output.write("\n");
  output.write(failures == 0u && headroom > 32u ? "RESULT PASS\n" : "RESULT FAIL\n");
  output.finish();
  cli();
  sleep_enable();
  sleep_cpu();  // interrupts off: simavr ends the simulation here
  return 0;
}
