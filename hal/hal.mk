# hal/: the Linux HAL (SocketCAN + CLOCK_MONOTONIC) and the in-memory bus for tests.
HAL_SRCS += hal/linux/ms_hal_linux.c hal/mem/ms_hal_mem.c
