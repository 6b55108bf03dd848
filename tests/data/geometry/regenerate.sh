#!/bin/sh
# Regenerate the golden files of tests/geometry.rs with real Radiance
# (oconv, getbbox, rtrace from the oracle install; override with RADIANCE_BIN).
set -e
cd "$(dirname "$0")"
rm -f ./*.golden
exec python3 gen.py
