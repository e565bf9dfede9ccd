/* See check.h. Every comparison is of bit patterns: the outputs must be the host's exactly. */
#include "check.h"
#include "vectors.h"

_Static_assert(sizeof(zmp_controller) == ZMP_CONTROLLER_SIZE, "zmp_controller size");
_Static_assert(_Alignof(zmp_controller) == ZMP_CONTROLLER_ALIGN, "zmp_controller align");
_Static_assert(sizeof(zmp_filter_state) == ZMP_FILTER_STATE_SIZE, "zmp_filter_state size");
_Static_assert(ZMP_VEC_LINKS <= ZMP_MAX_LINKS, "vectors fit zmp_input");

static uint32_t bits_of(float f) {
    union { float f; uint32_t u; } v;
    v.f = f;
    return v.u;
}

char *zmp_check_utoa(uint32_t v, char *buf) {
    char tmp[11];
    int n = 0;
    do {
        tmp[n++] = (char)('0' + v % 10);
        v /= 10;
    } while (v);
    for (int i = 0; i < n; i++) buf[i] = tmp[n - 1 - i];
    buf[n] = 0;
    return buf;
}

static void print_u(zmp_check_print print, uint32_t v) {
    char buf[11];
    print(zmp_check_utoa(v, buf));
}

static void print_hex(zmp_check_print print, uint32_t v) {
    char buf[11] = "0x";
    for (int i = 0; i < 8; i++) buf[2 + i] = "0123456789abcdef"[(v >> (28 - 4 * i)) & 0xf];
    buf[10] = 0;
    print(buf);
}

static int starts_with(const char *s, const char *prefix) {
    while (*prefix)
        if (*s++ != *prefix++) return 0;
    return 1;
}

uint32_t zmp_check_ticks(void) { return ZMP_VEC_TICKS; }
uint32_t zmp_check_closed_loop_ticks(void) { return ZMP_VEC_CLOSED_LOOP_TICKS; }

zmp_input zmp_check_input(uint32_t k) {
    const uint32_t *row = zmp_vec_inputs[k];
    zmp_input in = {{0}, {0}, {0}, 0, {0}};
    for (int j = 0; j < ZMP_VEC_LINKS; j++) {
        in.q[j] = zmp_vec_f32(row[ZMP_VEC_COL_Q + j]);
        in.qd[j] = zmp_vec_f32(row[ZMP_VEC_COL_QD + j]);
        in.torques[j] = zmp_vec_f32(row[ZMP_VEC_COL_TORQUES + j]);
    }
    for (int c = 0; c < 4; c++) in.corner_forces[c] = zmp_vec_f32(row[ZMP_VEC_COL_CORNER_FORCES + c]);
    in.k_ref = zmp_vec_f32(row[ZMP_VEC_COL_K_REF]);
    return in;
}

void zmp_check_setup(zmp_model *model, zmp_config *config) {
    *model = zmp_vec_model();
    *config = zmp_config_with_additions(zmp_config_default(model));
    zmp_vec_friction(&config->estimator);
}

/* Ticks `ctl` through ticks [from, to) and compares each with the host; returns mismatches. */
static uint32_t run(zmp_controller *ctl, uint32_t from, uint32_t to, zmp_check_print print,
                    uint32_t *exact, uint32_t *status_seen) {
    uint32_t bad = 0;
    for (uint32_t k = from; k < to; k++) {
        zmp_input in = zmp_check_input(k);
        zmp_output out;
        zmp_controller_tick(ctl, &in, &out);
        const float got[ZMP_VEC_OUTPUT_WIDTH] = {
#define ZMP_CHECK_FIELD(name) out.name,
            ZMP_VEC_OUTPUTS(ZMP_CHECK_FIELD)
#undef ZMP_CHECK_FIELD
        };
        int ok = out.status == zmp_vec_status[k];
        for (int i = 0; i < ZMP_VEC_OUTPUT_WIDTH; i++) {
            if (bits_of(got[i]) == zmp_vec_outputs[k][i]) {
                (*exact)++;
            } else {
                ok = 0;
            }
        }
        *status_seen |= out.status;
        if (!ok && ++bad <= 5) {
            print("mismatch at tick ");
            print_u(print, k);
            print(": status ");
            print_hex(print, out.status);
            print(" vs host ");
            print_hex(print, zmp_vec_status[k]);
            print(", ankle_torque ");
            print_hex(print, bits_of(out.ankle_torque));
            print(" vs host ");
            print_hex(print, zmp_vec_outputs[k][0]);
            print("\n");
        }
    }
    return bad;
}

static uint32_t expect(int ok, const char *what, zmp_check_print print) {
    if (ok) return 0;
    print("FAILED: ");
    print(what);
    print("\n");
    return 1;
}

/* Each defect gives its code from zmp_controller_init, and zmp_error_str names it. */
static uint32_t init_errors(zmp_check_print print) {
    static zmp_controller ctl;
    zmp_model m;
    zmp_config c;
    uint32_t failed = 0;
    struct {
        int32_t code;
        const char *name;
        int defect;
    } cases[] = {
        {ZMP_ERR_MODEL_LINK_COUNT, "ZMP_ERR_MODEL_LINK_COUNT", 0},
        {ZMP_ERR_MODEL_NON_POSITIVE_MASS, "ZMP_ERR_MODEL_NON_POSITIVE_MASS", 1},
        {ZMP_ERR_MODEL_CORNER_OUTSIDE_SOLE, "ZMP_ERR_MODEL_CORNER_OUTSIDE_SOLE", 2},
        {ZMP_ERR_GAIN, "ZMP_ERR_GAIN", 3},
        {ZMP_ERR_DT, "ZMP_ERR_DT", 4},
        {ZMP_ERR_TANGENTIAL_KIND, "ZMP_ERR_TANGENTIAL_KIND", 5},
        {ZMP_ERR_MODEL_NEEDS_ESTIMATOR, "ZMP_ERR_MODEL_NEEDS_ESTIMATOR", 6},
        {ZMP_ERR_NULL_POINTER, "ZMP_ERR_NULL_POINTER", 7},
        {ZMP_OK, "ZMP_OK", 8},
    };
    for (unsigned i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        zmp_check_setup(&m, &c);
        const zmp_model *mp = &m;
        switch (cases[i].defect) {
        case 0: m.n_links = 7; break;
        case 1: m.foot.mass = 0.0f; break;
        case 2: m.foot.corners[1].x = 1.0f; break;
        case 3: c.gain = -1.0f; break;
        case 4: c.dt = 0.0f; break;
        case 5: c.tangential.kind = 9; break;
        case 6: c.estimator.enabled = 0; break;
        case 7: mp = 0; break;
        default: break;
        }
        int32_t got = zmp_controller_init(&ctl, mp, &c);
        const char *text = zmp_error_str(got);
        if (got != cases[i].code || !starts_with(text, cases[i].name)) {
            print("FAILED: init error ");
            print(cases[i].name);
            print(": got ");
            print(text);
            print("\n");
            failed++;
        }
    }
    failed += expect(starts_with(zmp_error_str(12345), "unknown"), "zmp_error_str(12345)", print);
    return failed;
}

uint32_t zmp_check_all(zmp_check_print print) {
    static zmp_controller ctl, moved, never; /* zero-filled, as a C static is */
    uint32_t failed = 0, exact = 0, status_seen = 0, bad;
    zmp_model model, builtin = zmp_model_desktop_leg();
    zmp_config config;
    zmp_check_setup(&model, &config);

    /* The model of the vectors is the built-in desktop leg, byte for byte. */
    const uint8_t *a = (const uint8_t *)&model, *b = (const uint8_t *)&builtin;
    int same = 1;
    for (unsigned i = 0; i < sizeof model; i++) same &= a[i] == b[i];
    failed += expect(same, "zmp_model_desktop_leg() equals the vectors' model", print);

    /* A tick on a controller never initialised: NOT_RUN, zero torque. */
    zmp_input in0 = zmp_check_input(0);
    zmp_output out;
    out.ankle_torque = 1.0f;
    zmp_controller_tick(&never, &in0, &out);
    failed += expect(out.status == ZMP_STATUS_NOT_RUN && out.ankle_torque == 0.0f,
                     "an uninitialised controller reports ZMP_STATUS_NOT_RUN", print);

    failed += init_errors(print);

    /* The vectors, bit for bit. Half-way through the closed loop, the filter state is read
     * and restored into a second controller, which then runs the rest of the vectors. */
    int32_t err = zmp_controller_init(&ctl, &model, &config);
    if (err != ZMP_OK) {
        print("FAILED: init: ");
        print(zmp_error_str(err));
        print("\n");
        return failed + 1;
    }
    const uint32_t half = ZMP_VEC_CLOSED_LOOP_TICKS / 2;
    bad = run(&ctl, 0, half, print, &exact, &status_seen);
    zmp_filter_state state;
    err = zmp_controller_filter_state(&ctl, &state);
    failed += expect(err == ZMP_OK && state.has_joint_estimate && state.has_observer_previous,
                     "zmp_controller_filter_state", print);
    failed += expect(zmp_controller_init(&moved, &model, &config) == ZMP_OK
                         && zmp_controller_set_filter_state(&moved, &state) == ZMP_OK,
                     "zmp_controller_set_filter_state", print);
    uint32_t moved_exact = 0, moved_seen = 0;
    uint32_t moved_bad = run(&moved, half, ZMP_VEC_TICKS, print, &moved_exact, &moved_seen);
    bad += run(&ctl, half, ZMP_VEC_TICKS, print, &exact, &status_seen);

    print("compared ");
    print_u(print, ZMP_VEC_TICKS);
    print(" ticks x ");
    print_u(print, ZMP_VEC_OUTPUT_WIDTH);
    print(" outputs: ");
    print_u(print, exact);
    print(" bit-exact, ");
    print_u(print, bad);
    print(" ticks differ; status flags seen ");
    print_hex(print, status_seen);
    print("\nrestored from the filter state at tick ");
    print_u(print, half);
    print(": ");
    print_u(print, moved_exact);
    print(" outputs bit-exact, ");
    print_u(print, moved_bad);
    print(" ticks differ\n");
    failed += expect(bad == 0, "every output and status equals the host's", print);
    failed += expect(moved_bad == 0, "the restored controller equals the host's", print);
    const uint32_t all = ZMP_STATUS_CLAMPED | ZMP_STATUS_SATURATED | ZMP_STATUS_UNLOADED
                         | ZMP_STATUS_INVALID_JOINT | ZMP_STATUS_INVALID_FORCE
                         | ZMP_STATUS_INVALID_REFERENCE | ZMP_STATUS_OVERFLOW
                         | ZMP_STATUS_INVALID_TORQUE;
    failed += expect((status_seen & all) == all, "the vectors visit every status flag", print);
    return failed;
}
