/* ms_proto.c - the message table and the table-driven signal codec. */
#include "ms_proto.h"

#include "ms_e2e.h"
#include "ms_text.h"

/* Angles and the demand within +-pi/2, rounded down so that the limit is never above pi/2. */
#define Q29_HALF_PI MS_Q29_PI_2_DOWN
#define Q16_SPEED_MAX (100 * 65536)   /* 100 m/s = 360 km/h: far beyond any wheeled vehicle */

/* E2E data IDs (never sent; folded into the CRC). */
#define DID_DEMAND 0x0A01u
#define DID_SPEED  0x0A02u
#define DID_WHEEL  0x0A10u   /* + axle */
#define DID_STATUS 0x0A20u

#define SIG_CRC { MS_TEXT("CRC"), 0, 8, false, MS_SIG_CRC, 0, 0, 0, 255, "", \
    MS_TEXT("E2E CRC-8 SAE J1850 (poly 0x1D, init 0xFF, xor-out 0xFF) over the data ID (low, high) and bytes 1..7"), NULL, 0, false, MS_MUX_ALWAYS }
#define SIG_COUNTER { MS_TEXT("AliveCounter"), 8, 4, false, MS_SIG_COUNTER, 0, 0, 0, 15, "", \
    MS_TEXT("E2E alive counter, +1 mod 16 per frame"), NULL, 0, false, MS_MUX_ALWAYS }

#define NSIG(a) ((uint8_t)(sizeof(a) / sizeof((a)[0])))

/* Signal indices inside each message: the tables below are initialised by
 * these indices, so an index always names the signal it is used for. */
enum { SI_CRC = 0, SI_CTR = 1 };
enum { DEM_KIND = 2, DEM_MAPPING, DEM_FRACTION, DEM_ANGLE, DEM_SEQ, DEM_N };
enum { SPD_VALID = 2, SPD_VALUE, SPD_SEQ, SPD_N };
enum { WHL_ECHO = 2, WHL_LEFT, WHL_RIGHT, WHL_N };
enum { STS_STATE = 2, STS_CORE, STS_FAULTS, STS_OVERRUNS, STS_SEQ, STS_N };
enum { HB_STATE = 0, HB_COUNTER, HB_N };

static const ms_val_name kind_values[] = { { 0, MS_TEXT("Fraction") }, { 1, MS_TEXT("Angle") } };
static const ms_val_name mapping_values[] = { { 0, MS_TEXT("Linear") }, { 1, MS_TEXT("Ackermann") } };
static const ms_val_name valid_values[] = { { 0, MS_TEXT("Invalid") }, { 1, MS_TEXT("Valid") } };
static const ms_val_name state_values[] = { { 0, MS_TEXT("Init") }, { 1, MS_TEXT("Active") }, { 2, MS_TEXT("Safe") } };
/* Bit fields: 0 and every single bit (MS_ST_* of ms_steer.h, MS_FLT_* above). */
static const ms_val_name core_status_values[] = {
    { 0, MS_TEXT("None") }, { MS_ST_SAFE, MS_TEXT("Safe") }, { MS_ST_DEMAND_TIMEOUT, MS_TEXT("DemandTimeout") },
    { MS_ST_DEMAND_RANGE, MS_TEXT("DemandRange") }, { MS_ST_SPEED_MISSING, MS_TEXT("SpeedMissing") },
    { MS_ST_SPEED_RANGE, MS_TEXT("SpeedRange") }, { MS_ST_SATURATED, MS_TEXT("Saturated") }, { MS_ST_RATE_LIMITED, MS_TEXT("RateLimited") },
    { MS_ST_REAR_FADED, MS_TEXT("RearFaded") }, { MS_ST_BAD_INPUT, MS_TEXT("BadInput") },
};
static const ms_val_name fault_values[] = {
    { 0, MS_TEXT("None") }, { MS_FLT_DEMAND_CRC, MS_TEXT("DemandCrc") }, { MS_FLT_DEMAND_SEQ, MS_TEXT("DemandSequence") },
    { MS_FLT_DEMAND_STALE, MS_TEXT("DemandStale") }, { MS_FLT_DEMAND_INVALID, MS_TEXT("DemandInvalid") },
    { MS_FLT_SPEED_CRC, MS_TEXT("SpeedCrc") }, { MS_FLT_SPEED_SEQ, MS_TEXT("SpeedSequence") }, { MS_FLT_SPEED_STALE, MS_TEXT("SpeedStale") },
    { MS_FLT_SPEED_INVALID, MS_TEXT("SpeedInvalid") }, { MS_FLT_BUS, MS_TEXT("BusError") }, { MS_FLT_TX, MS_TEXT("TxFailed") },
    { MS_FLT_OVERRUN, MS_TEXT("Overrun") }, { MS_FLT_ECU, MS_TEXT("EcuFault") },
};

static const ms_signal_def demand_sigs[] = {
    [SI_CRC] = SIG_CRC,
    [SI_CTR] = SIG_COUNTER,
    [DEM_KIND] = { MS_TEXT("DemandKind"), 12, 1, false, MS_SIG_MULTIPLEXOR, 0, 0, 0, 1, "",
      MS_TEXT("Multiplexor: 0 = the demand is DemandFraction (of full lock), 1 = DemandAngle (axle 1's inner wheel)"),
      kind_values, 2, false, MS_MUX_ALWAYS },
    [DEM_MAPPING] = { MS_TEXT("Mapping"), 13, 1, false, MS_SIG_DATA, 0, 0, 0, 1, "",
      MS_TEXT("0: linear (each wheel in proportion to its maximum), 1: Ackermann"), mapping_values, 2, false, MS_MUX_ALWAYS },
    [DEM_FRACTION] = { MS_TEXT("DemandFraction"), 16, 32, true, MS_SIG_DATA, 29, 0, -MS_Q29_ONE, MS_Q29_ONE, MS_TEXT("1"),
      MS_TEXT("Steering demand as a fraction of full lock (1 = full lock to the left), raw Q2.29 (bit-exact); + = left"),
      NULL, 0, false, 0 },
    [DEM_ANGLE] = { MS_TEXT("DemandAngle"), 16, 32, true, MS_SIG_DATA, 29, 0, -Q29_HALF_PI, Q29_HALF_PI, MS_TEXT("rad"),
      MS_TEXT("Steering demand as the angle of axle 1's inner wheel, raw Q2.29 (bit-exact), ISO 8855 (+ = left); "
      "beyond the vehicle's maximum inner angle it is discarded"), NULL, 0, false, 1 },
    [DEM_SEQ] = { MS_TEXT("DemandSeq"), 48, 16, false, MS_SIG_DATA, 0, 0, 0, 65535, "",
      MS_TEXT("Sender's step number, echoed in MS_Status.DemandSeqEcho"), NULL, 0, false, MS_MUX_ALWAYS },
};

static const ms_signal_def speed_sigs[] = {
    [SI_CRC] = SIG_CRC,
    [SI_CTR] = SIG_COUNTER,
    [SPD_VALID] = { MS_TEXT("SpeedValid"), 12, 1, false, MS_SIG_DATA, 0, 0, 0, 1, "",
      MS_TEXT("0: the sender has no valid speed (the node enters its safe state)"), valid_values, 2, false, MS_MUX_ALWAYS },
    [SPD_VALUE] = { MS_TEXT("Speed"), 16, 32, true, MS_SIG_DATA, 16, 0, -Q16_SPEED_MAX, Q16_SPEED_MAX, MS_TEXT("m/s"),
      MS_TEXT("Vehicle speed, raw Q15.16 (bit-exact); + = forward"), NULL, 0, false, MS_MUX_ALWAYS },
    [SPD_SEQ] = { MS_TEXT("SpeedSeq"), 48, 16, false, MS_SIG_DATA, 0, 0, 0, 65535, "",
      MS_TEXT("Sender's step number (informative)"), NULL, 0, false, MS_MUX_ALWAYS },
};

static const ms_signal_def wheel_sigs[] = {
    [SI_CRC] = SIG_CRC,
    [SI_CTR] = SIG_COUNTER,
    [WHL_ECHO] = { MS_TEXT("DemandCounterEcho"), 12, 4, false, MS_SIG_DATA, 0, 0, 0, 15, "",
      MS_TEXT("AliveCounter of the demand frame the step used"), NULL, 0, false, MS_MUX_ALWAYS },
    [WHL_LEFT] = { MS_TEXT("AngleLeft"), 16, 24, true, MS_SIG_DATA, 29, 7, -Q29_HALF_PI, Q29_HALF_PI, MS_TEXT("rad"),
      MS_TEXT("Left wheel angle command, ISO 8855 (+ = left), 2^-22 rad resolution"), NULL, 0, false, MS_MUX_ALWAYS },
    [WHL_RIGHT] = { MS_TEXT("AngleRight"), 40, 24, true, MS_SIG_DATA, 29, 7, -Q29_HALF_PI, Q29_HALF_PI, MS_TEXT("rad"),
      MS_TEXT("Right wheel angle command, ISO 8855 (+ = left), 2^-22 rad resolution"), NULL, 0, false, MS_MUX_ALWAYS },
};

static const ms_signal_def status_sigs[] = {
    [SI_CRC] = SIG_CRC,
    [SI_CTR] = SIG_COUNTER,
    [STS_STATE] = { MS_TEXT("NodeState"), 12, 4, false, MS_SIG_DATA, 0, 0, 0, 2, "", MS_TEXT("Node state"), state_values, 3, false, MS_MUX_ALWAYS },
    [STS_CORE] = { MS_TEXT("CoreStatus"), 16, 12, false, MS_SIG_DATA, 0, 0, 0, 4095, "",
      MS_TEXT("Bit field: MS_ST_* bits of the last core step, the sum of the named values (see docs/can.md)"),
      core_status_values, NSIG(core_status_values), true, MS_MUX_ALWAYS },
    [STS_FAULTS] = { MS_TEXT("FaultBits"), 28, 12, false, MS_SIG_DATA, 0, 0, 0, 4095, "",
      MS_TEXT("Bit field: MS_FLT_* bits, the sum of the named values; stale bits are levels, the others latched since "
      "the last status frame"), fault_values, NSIG(fault_values), true, MS_MUX_ALWAYS },
    [STS_OVERRUNS] = { MS_TEXT("Overruns"), 40, 8, false, MS_SIG_DATA, 0, 0, 0, 255, "",
      MS_TEXT("Cycles that missed their deadline since start, saturating at 255"), NULL, 0, false, MS_MUX_ALWAYS },
    [STS_SEQ] = { MS_TEXT("DemandSeqEcho"), 48, 16, false, MS_SIG_DATA, 0, 0, 0, 65535, "",
      MS_TEXT("DemandSeq of the demand the last step used"), NULL, 0, false, MS_MUX_ALWAYS },
};

static const ms_signal_def heartbeat_sigs[] = {
    [HB_STATE] = { MS_TEXT("NodeState"), 0, 8, false, MS_SIG_DATA, 0, 0, 0, 2, "", MS_TEXT("Node state"), state_values, 3, false, MS_MUX_ALWAYS },
    [HB_COUNTER] = { MS_TEXT("HeartbeatCounter"), 8, 8, false, MS_SIG_DATA, 0, 0, 0, 255, "", MS_TEXT("+1 mod 256 per heartbeat"), NULL, 0, false, MS_MUX_ALWAYS },
};

/* Every index enum covers its whole table (no signal without a name). */
_Static_assert(NSIG(demand_sigs) == DEM_N, "demand_sigs and DEM_* differ");
_Static_assert(NSIG(speed_sigs) == SPD_N, "speed_sigs and SPD_* differ");
_Static_assert(NSIG(wheel_sigs) == WHL_N, "wheel_sigs and WHL_* differ");
_Static_assert(NSIG(status_sigs) == STS_N, "status_sigs and STS_* differ");
_Static_assert(NSIG(heartbeat_sigs) == HB_N, "heartbeat_sigs and HB_* differ");

#define WHEEL_MSG(n) { MS_ID_WHEEL_BASE + (n) - 1u, MS_TEXT("MS_WheelCmdAxle" #n), 8, 10000, 50000, \
    (uint16_t)(DID_WHEEL + (n) - 1u), MS_TEXT(MS_PROTO_NODE_STEER), MS_TEXT(MS_PROTO_NODE_VEHICLE), \
    MS_TEXT("Wheel angle commands of axle " #n " (sent only for configured axles)"), wheel_sigs, NSIG(wheel_sigs) }

const ms_msg_def ms_proto_msgs[MS_MSG_COUNT] = {
    [MS_MSG_DEMAND] = { MS_ID_DEMAND, MS_TEXT("MS_DriverDemand"), 8, 10000, 50000, DID_DEMAND, MS_TEXT(MS_PROTO_NODE_VEHICLE),
      MS_TEXT(MS_PROTO_NODE_STEER), MS_TEXT("Driver steering demand; in --trigger rx mode each frame triggers one step"),
      demand_sigs, NSIG(demand_sigs) },
    [MS_MSG_SPEED] = { MS_ID_SPEED, MS_TEXT("MS_VehicleSpeed"), 8, 10000, 50000, DID_SPEED, MS_TEXT(MS_PROTO_NODE_VEHICLE),
      MS_TEXT(MS_PROTO_NODE_STEER), MS_TEXT("Vehicle speed"), speed_sigs, NSIG(speed_sigs) },
    [MS_MSG_WHEEL_1] = WHEEL_MSG(1), WHEEL_MSG(2), WHEEL_MSG(3), WHEEL_MSG(4), WHEEL_MSG(5), WHEEL_MSG(6),
    [MS_MSG_STATUS] = { MS_ID_STATUS, MS_TEXT("MS_Status"), 8, 10000, 50000, DID_STATUS, MS_TEXT(MS_PROTO_NODE_STEER),
      MS_TEXT(MS_PROTO_NODE_VEHICLE), MS_TEXT("Steering node status, one per step"), status_sigs, NSIG(status_sigs) },
    [MS_MSG_HEARTBEAT] = { MS_ID_HEARTBEAT, MS_TEXT("MS_Heartbeat"), 2, 100000, 300000, 0, MS_TEXT(MS_PROTO_NODE_STEER),
      MS_TEXT(MS_PROTO_NODE_VEHICLE), MS_TEXT("Liveness of the steering node (not E2E protected: it feeds no control)"),
      heartbeat_sigs, NSIG(heartbeat_sigs) },
};

_Static_assert(MS_MSG_STATUS == MS_MSG_WHEEL_1 + 6, "the table lists six wheel messages");

bool ms_proto_find(uint32_t id, ms_msg_index *out)
{
    for (unsigned i = 0; i < (unsigned)MS_MSG_COUNT; i++) {
        if (ms_proto_msgs[i].id == id) {
            if (out)
                *out = (ms_msg_index)i;
            return true;
        }
    }
    return false;
}

static bool str_eq(const char *a, const char *b)
{
    while (*a && *a == *b) {
        a++;
        b++;
    }
    return *a == *b;
}

bool ms_proto_find_signal(ms_msg_index m, const char *name, size_t *out)
{
    if ((unsigned)m >= (unsigned)MS_MSG_COUNT || !name)
        return false;
    const ms_msg_def *d = &ms_proto_msgs[m];
    for (size_t i = 0; i < d->n_signals; i++) {
        if (str_eq(d->signals[i].name, name)) {
            if (out)
                *out = i;
            return true;
        }
    }
    return false;
}

int64_t ms_proto_quantize(const ms_signal_def *s, int64_t v)
{
    return ms_rshift_round64(v, s->lsb_shift) * ((int64_t)1 << s->lsb_shift);
}

ms_q29_t ms_proto_wheel_angle_on_bus(ms_q29_t angle_rad)
{
    return (ms_q29_t)ms_proto_quantize(&wheel_sigs[WHL_LEFT], angle_rad);
}

static void put_bits(uint8_t *data, uint8_t start, uint8_t len, uint64_t raw)
{
    for (uint8_t b = 0; b < len; b++) {
        unsigned pos = (unsigned)start + b;
        uint8_t mask = (uint8_t)(1u << (pos % 8u));
        if ((raw >> b) & 1u)
            data[pos / 8u] = (uint8_t)(data[pos / 8u] | mask);
        else
            data[pos / 8u] = (uint8_t)(data[pos / 8u] & (uint8_t)~mask);
    }
}

static uint64_t get_bits(const uint8_t *data, uint8_t start, uint8_t len)
{
    uint64_t raw = 0;
    for (uint8_t b = 0; b < len; b++) {
        unsigned pos = (unsigned)start + b;
        raw |= (uint64_t)(((unsigned)data[pos / 8u] >> (pos % 8u)) & 1u) << b;
    }
    return raw;
}

ms_proto_status ms_proto_put(const ms_signal_def *s, uint8_t *data, int64_t value)
{
    if (!s || !data || s->bit_len == 0u || s->bit_len > 32u)
        return MS_PROTO_E_ARG;
    if (value < s->min_value || value > s->max_value)
        return MS_PROTO_E_RANGE;
    int64_t raw = ms_rshift_round64(value, s->lsb_shift);
    int64_t lo = s->is_signed ? -((int64_t)1 << (s->bit_len - 1u)) : 0;
    int64_t hi = s->is_signed ? ((int64_t)1 << (s->bit_len - 1u)) - 1 : ((int64_t)1 << s->bit_len) - 1;
    if (raw < lo || raw > hi)
        return MS_PROTO_E_RANGE;
    /* Two's complement bit pattern of raw in bit_len bits. */
    uint64_t bits = (uint64_t)raw & (((uint64_t)1 << s->bit_len) - 1u);
    put_bits(data, s->start_bit, s->bit_len, bits);
    return MS_PROTO_OK;
}

ms_proto_status ms_proto_get(const ms_signal_def *s, const uint8_t *data, int64_t *value)
{
    if (!s || !data || !value || s->bit_len == 0u || s->bit_len > 32u)
        return MS_PROTO_E_ARG;
    uint64_t bits = get_bits(data, s->start_bit, s->bit_len);
    int64_t raw = (int64_t)bits;
    if (s->is_signed && (bits >> (s->bit_len - 1u)) & 1u)
        raw -= (int64_t)1 << s->bit_len;
    int64_t v = raw * ((int64_t)1 << s->lsb_shift);
    if (v < s->min_value || v > s->max_value)
        return MS_PROTO_E_RANGE;
    *value = v;
    return MS_PROTO_OK;
}

/* Encoding helpers: begin a frame, put a named-by-index signal. */
static void frame_begin(ms_msg_index m, ms_can_frame *out)
{
    *out = (ms_can_frame){0};
    out->id = ms_proto_msgs[m].id;
    out->len = ms_proto_msgs[m].dlc;
}

static ms_proto_status put_sig(ms_msg_index m, size_t i, ms_can_frame *f, int64_t v)
{
    return ms_proto_put(&ms_proto_msgs[m].signals[i], f->data, v);
}

static ms_proto_status get_sig(ms_msg_index m, size_t i, const ms_can_frame *f, int64_t *v)
{
    return ms_proto_get(&ms_proto_msgs[m].signals[i], f->data, v);
}

static void frame_protect(ms_msg_index m, ms_can_frame *f, uint8_t counter)
{
    ms_e2e_protect(ms_proto_msgs[m].data_id, f->data, f->len, counter);
}

/* Common checks of a received frame against message m. */
static ms_proto_status frame_check(ms_msg_index m, const ms_can_frame *f)
{
    if (f->flags & (MS_CAN_FLAG_EXTENDED | MS_CAN_FLAG_RTR | MS_CAN_FLAG_ERROR))
        return MS_PROTO_E_ID;
    if (f->id != ms_proto_msgs[m].id)
        return MS_PROTO_E_ID;
    if (f->len != ms_proto_msgs[m].dlc)
        return MS_PROTO_E_LENGTH;
    return MS_PROTO_OK;
}


#define TRY(expr) do { ms_proto_status st_ = (expr); if (st_ != MS_PROTO_OK) return st_; } while (0)

ms_proto_status ms_proto_encode_demand(const ms_msg_demand *m, uint8_t counter, ms_can_frame *out)
{
    if (!m || !out)
        return MS_PROTO_E_ARG;
    if ((m->kind != MS_DEMAND_FRACTION && m->kind != MS_DEMAND_ANGLE) ||
        (m->mapping != MS_MAP_LINEAR && m->mapping != MS_MAP_ACKERMANN))
        return MS_PROTO_E_RANGE;
    frame_begin(MS_MSG_DEMAND, out);
    TRY(put_sig(MS_MSG_DEMAND, DEM_KIND, out, (int64_t)m->kind));
    TRY(put_sig(MS_MSG_DEMAND, DEM_MAPPING, out, (int64_t)m->mapping));
    /* DemandKind multiplexes the value: each kind has its own range. */
    TRY(put_sig(MS_MSG_DEMAND, m->kind == MS_DEMAND_FRACTION ? DEM_FRACTION : DEM_ANGLE, out, m->demand));
    TRY(put_sig(MS_MSG_DEMAND, DEM_SEQ, out, m->seq));
    frame_protect(MS_MSG_DEMAND, out, counter);
    return MS_PROTO_OK;
}

ms_proto_status ms_proto_decode_demand(const ms_can_frame *f, ms_msg_demand *out)
{
    if (!f || !out)
        return MS_PROTO_E_ARG;
    TRY(frame_check(MS_MSG_DEMAND, f));
    int64_t kind, mapping, v, seq;
    TRY(get_sig(MS_MSG_DEMAND, DEM_KIND, f, &kind));
    TRY(get_sig(MS_MSG_DEMAND, DEM_MAPPING, f, &mapping));
    /* A fraction of full lock beyond 1 is meaningless: the multiplexed
     * signal's range rejects it here rather than let the core clip it. */
    TRY(get_sig(MS_MSG_DEMAND, kind == 0 ? DEM_FRACTION : DEM_ANGLE, f, &v));
    TRY(get_sig(MS_MSG_DEMAND, DEM_SEQ, f, &seq));
    out->kind = kind ? MS_DEMAND_ANGLE : MS_DEMAND_FRACTION;
    out->mapping = mapping ? MS_MAP_ACKERMANN : MS_MAP_LINEAR;
    out->demand = (ms_q29_t)v;
    out->seq = (uint16_t)seq;
    return MS_PROTO_OK;
}

ms_proto_status ms_proto_encode_speed(const ms_msg_speed *m, uint8_t counter, ms_can_frame *out)
{
    if (!m || !out)
        return MS_PROTO_E_ARG;
    frame_begin(MS_MSG_SPEED, out);
    TRY(put_sig(MS_MSG_SPEED, SPD_VALID, out, m->valid ? 1 : 0));
    TRY(put_sig(MS_MSG_SPEED, SPD_VALUE, out, m->speed_mps));
    TRY(put_sig(MS_MSG_SPEED, SPD_SEQ, out, m->seq));
    frame_protect(MS_MSG_SPEED, out, counter);
    return MS_PROTO_OK;
}

ms_proto_status ms_proto_decode_speed(const ms_can_frame *f, ms_msg_speed *out)
{
    if (!f || !out)
        return MS_PROTO_E_ARG;
    TRY(frame_check(MS_MSG_SPEED, f));
    int64_t valid, v, seq;
    TRY(get_sig(MS_MSG_SPEED, SPD_VALID, f, &valid));
    TRY(get_sig(MS_MSG_SPEED, SPD_VALUE, f, &v));
    TRY(get_sig(MS_MSG_SPEED, SPD_SEQ, f, &seq));
    out->valid = valid != 0;
    out->speed_mps = (ms_q16_t)v;
    out->seq = (uint16_t)seq;
    return MS_PROTO_OK;
}

ms_proto_status ms_proto_encode_wheel(uint8_t axle, const ms_msg_wheel *m, uint8_t counter, ms_can_frame *out)
{
    if (!m || !out || axle >= MS_MAX_AXLES)
        return MS_PROTO_E_ARG;
    ms_msg_index mi = (ms_msg_index)(MS_MSG_WHEEL_1 + axle);
    frame_begin(mi, out);
    TRY(put_sig(mi, WHL_ECHO, out, m->demand_counter));
    TRY(put_sig(mi, WHL_LEFT, out, m->angle_rad[MS_LEFT]));
    TRY(put_sig(mi, WHL_RIGHT, out, m->angle_rad[MS_RIGHT]));
    frame_protect(mi, out, counter);
    return MS_PROTO_OK;
}

ms_proto_status ms_proto_decode_wheel(const ms_can_frame *f, uint8_t *axle, ms_msg_wheel *out)
{
    if (!f || !out || !axle)
        return MS_PROTO_E_ARG;
    if (f->id < MS_ID_WHEEL_BASE || f->id >= MS_ID_WHEEL_BASE + MS_MAX_AXLES)
        return MS_PROTO_E_ID;
    uint8_t a = (uint8_t)(f->id - MS_ID_WHEEL_BASE);
    ms_msg_index mi = (ms_msg_index)(MS_MSG_WHEEL_1 + a);
    TRY(frame_check(mi, f));
    int64_t echo, l, r;
    TRY(get_sig(mi, WHL_ECHO, f, &echo));
    TRY(get_sig(mi, WHL_LEFT, f, &l));
    TRY(get_sig(mi, WHL_RIGHT, f, &r));
    *axle = a;
    out->demand_counter = (uint8_t)echo;
    out->angle_rad[MS_LEFT] = (ms_q29_t)l;
    out->angle_rad[MS_RIGHT] = (ms_q29_t)r;
    return MS_PROTO_OK;
}

ms_proto_status ms_proto_encode_status(const ms_msg_status *m, uint8_t counter, ms_can_frame *out)
{
    if (!m || !out)
        return MS_PROTO_E_ARG;
    frame_begin(MS_MSG_STATUS, out);
    TRY(put_sig(MS_MSG_STATUS, STS_STATE, out, m->state));
    TRY(put_sig(MS_MSG_STATUS, STS_CORE, out, m->core_status));
    TRY(put_sig(MS_MSG_STATUS, STS_FAULTS, out, m->faults));
    TRY(put_sig(MS_MSG_STATUS, STS_OVERRUNS, out, m->overruns));
    TRY(put_sig(MS_MSG_STATUS, STS_SEQ, out, m->demand_seq));
    frame_protect(MS_MSG_STATUS, out, counter);
    return MS_PROTO_OK;
}

ms_proto_status ms_proto_decode_status(const ms_can_frame *f, ms_msg_status *out)
{
    if (!f || !out)
        return MS_PROTO_E_ARG;
    TRY(frame_check(MS_MSG_STATUS, f));
    int64_t st, core, flt, ovr, seq;
    TRY(get_sig(MS_MSG_STATUS, STS_STATE, f, &st));
    TRY(get_sig(MS_MSG_STATUS, STS_CORE, f, &core));
    TRY(get_sig(MS_MSG_STATUS, STS_FAULTS, f, &flt));
    TRY(get_sig(MS_MSG_STATUS, STS_OVERRUNS, f, &ovr));
    TRY(get_sig(MS_MSG_STATUS, STS_SEQ, f, &seq));
    out->state = (uint8_t)st;
    out->core_status = (uint16_t)core;
    out->faults = (uint16_t)flt;
    out->overruns = (uint8_t)ovr;
    out->demand_seq = (uint16_t)seq;
    return MS_PROTO_OK;
}

ms_proto_status ms_proto_encode_heartbeat(const ms_msg_heartbeat *m, ms_can_frame *out)
{
    if (!m || !out)
        return MS_PROTO_E_ARG;
    frame_begin(MS_MSG_HEARTBEAT, out);
    TRY(put_sig(MS_MSG_HEARTBEAT, HB_STATE, out, m->state));
    TRY(put_sig(MS_MSG_HEARTBEAT, HB_COUNTER, out, m->counter));
    return MS_PROTO_OK;
}

ms_proto_status ms_proto_decode_heartbeat(const ms_can_frame *f, ms_msg_heartbeat *out)
{
    if (!f || !out)
        return MS_PROTO_E_ARG;
    TRY(frame_check(MS_MSG_HEARTBEAT, f));
    int64_t st, ctr;
    TRY(get_sig(MS_MSG_HEARTBEAT, HB_STATE, f, &st));
    TRY(get_sig(MS_MSG_HEARTBEAT, HB_COUNTER, f, &ctr));
    out->state = (uint8_t)st;
    out->counter = (uint8_t)ctr;
    return MS_PROTO_OK;
}

const char *ms_proto_status_name(ms_proto_status st)
{
    switch (st) {
    case MS_PROTO_OK: return "ok";
    case MS_PROTO_E_ID: return "id";
    case MS_PROTO_E_LENGTH: return "length";
    case MS_PROTO_E_RANGE: return "range";
    case MS_PROTO_E_ARG: return "arg";
    }
    return "unknown";
}
