#!/usr/bin/env bash
# Checks that the glove firmware fits the ATmega328P and prints its flash and RAM use.
# Flash = .text + .data (the initial values of .data live in flash), limit 32256 bytes: 32 KiB minus
# the Nano's 512-byte optiboot bootloader. Static RAM = .data + .bss, limit 2048 bytes; what is left
# is the stack (ISRs, the TWI and frame code need well under 300 bytes).
set -euo pipefail
elf="$1"
avr_size="${2:-avr-size}"
read -r text data bss < <("$avr_size" -A "$elf" | awk '$1==".text"{t=$2} $1==".data"{d=$2} $1==".bss"{b=$2} END{print t+0, d+0, b+0}')
flash=$((text + data))
ram=$((data + bss))
awk -v f="$flash" -v r="$ram" 'BEGIN{printf "glove firmware (ATmega328P): flash %d / 32256 bytes (%.1f %%), static RAM %d / 2048 bytes (%.1f %%), stack headroom %d bytes\n", f, 100*f/32256, r, 100*r/2048, 2048-r}'
[ "$flash" -le 32256 ] || { echo "flash over the limit"; exit 1; }
[ "$ram" -le 1700 ] || { echo "static RAM leaves less than 348 bytes of stack"; exit 1; }
