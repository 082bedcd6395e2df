/* bxcan_model.h - a behavioural model of the bxCAN register block for host tests.
 *
 * The driver (hal/bxcan/ms_bxcan.c built with -DMS_BXCAN_MODEL_IO) performs
 * every register access through ms_bxcan_model_read/write, which act on
 * bxcan_model.regs the way the controller does (RM0090 chapter 32): init-mode
 * handshake, write-1-to-clear flags, mailboxes owned by the hardware while
 * pending, registers the silicon ignores outside init mode, acceptance
 * filtering of received frames, the 3-deep FIFO 0 with overrun.  A write the
 * silicon would ignore is counted in `violations` (a test expects none).
 * One model instance (the hooks carry no context).
 */
#ifndef BXCAN_MODEL_H
#define BXCAN_MODEL_H

#include <stdbool.h>
#include <stdint.h>

#include "bxcan/ms_bxcan.h"

#define BXCAN_MODEL_LOG 64

typedef struct {
    ms_bxcan_regs regs;
    ms_can_frame fifo[3];        /* FIFO 0, fifo[0] is in the output mailbox */
    unsigned fifo_n;
    ms_can_frame sent[BXCAN_MODEL_LOG];  /* frames requested (TXRQ set), in request order */
    unsigned sent_mailbox[BXCAN_MODEL_LOG];
    unsigned n_sent;
    unsigned aborted[3];         /* mailbox aborts performed on ABRQ */
    unsigned violations;         /* writes the hardware would ignore */
    bool stuck_init;             /* never acknowledge INRQ (broken clock/transceiver) */
    unsigned tec9;               /* 9-bit transmit error counter */
} bxcan_model;

extern bxcan_model g_bxcan_model;

/* Reset values of RM0090 (filter banks get garbage: undefined after reset). */
void bxcan_model_reset(void);

/* A frame on the bus: 1 stored in FIFO 0, 0 rejected by the filters (or not in
 * normal mode), 2 stored with overrun (the FIFO was full, newest replaces last). */
int bxcan_model_rx(const ms_can_frame *f);

/* The frame in mailbox m finished: ok -> TXOK, else TERR. */
void bxcan_model_tx_complete(unsigned m, bool ok);

/* Set the error counters (tec 0..511, rec 0..255) and derive EWGF/EPVF/BOFF. */
void bxcan_model_set_errors(unsigned tec, unsigned rec);

/* Record a last error code 1..6 (stuff, form, ack, bit1, bit0, CRC). */
void bxcan_model_set_lec(unsigned lec);

/* Interrupt lines as the NVIC would see them. */
bool bxcan_model_irq_rx0(void);
bool bxcan_model_irq_tx(void);
bool bxcan_model_irq_sce(void);

#endif
