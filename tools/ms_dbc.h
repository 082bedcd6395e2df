/* ms_dbc.h - print the CAN protocol table (core/can/ms_proto) as a DBC file (host only). */
#ifndef MS_DBC_H
#define MS_DBC_H

#include <stdint.h>
#include <stdio.h>

/* Write the whole DBC text of ms_proto_msgs[] to f; returns 0, or -1 on a write error. */
int ms_dbc_write(FILE *f);

/* Exact plain decimal text of mant * 2^exp2 (no exponent notation, every digit
 * needed and no more: "1", "-100", "0.0000152587890625"); exp2 in [-62, 62 - bits of mant].
 * Every such number has a finite decimal expansion.  Returns 0, or -1 when buf is too short. */
int ms_dbc_format_exact(char *buf, size_t len, int64_t mant, int exp2);

#endif
