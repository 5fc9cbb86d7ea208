/* test_json.c - the JSON writer (src/host/json.c): exact output,
 * escaping, non-finite numbers, UTF-8 hygiene and misuse detection. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vvs/host/json.h"

static FILE *out;
static char buf[4096];

static void start(vvs_json_writer *w, int pretty)
{
    out = tmpfile();
    assert_non_null(out);
    vvs_json_init(w, out, pretty);
}

/* The text written so far. */
static const char *text(void)
{
    long n = ftell(out);
    assert_true(n >= 0 && (size_t)n < sizeof buf);
    rewind(out);
    assert_int_equal(fread(buf, 1, (size_t)n, out), (size_t)n);
    buf[n] = '\0';
    fclose(out);
    out = NULL;
    return buf;
}

static void test_compact(void **state)
{
    vvs_json_writer w;
    (void)state;
    start(&w, 0);
    vvs_json_obj_begin(&w);
    vvs_json_key(&w, "a");
    vvs_json_num(&w, 0.1);
    vvs_json_key(&w, "b");
    vvs_json_arr_begin(&w);
    vvs_json_int(&w, -3);
    vvs_json_bool(&w, 1);
    vvs_json_null(&w);
    vvs_json_str(&w, NULL);
    vvs_json_num(&w, (double)NAN);
    vvs_json_num(&w, (double)INFINITY);
    vvs_json_arr_end(&w);
    vvs_json_key(&w, "c");
    vvs_json_obj_begin(&w);
    vvs_json_obj_end(&w);
    vvs_json_key(&w, "d");
    vvs_json_arr_begin(&w);
    vvs_json_arr_end(&w);
    vvs_json_obj_end(&w);
    assert_int_equal(vvs_json_end(&w), VVS_OK);
    assert_string_equal(text(),
                        "{\"a\":0.10000000000000001,\"b\":[-3,true,null,null,null,null],"
                        "\"c\":{},\"d\":[]}\n");
}

static void test_pretty(void **state)
{
    vvs_json_writer w;
    (void)state;
    start(&w, 1);
    vvs_json_obj_begin(&w);
    vvs_json_key(&w, "pose");
    vvs_json_arr_begin_flat(&w);
    vvs_json_num(&w, 1.0);
    vvs_json_num(&w, 2.5);
    vvs_json_arr_end(&w);
    vvs_json_key(&w, "v");
    vvs_json_arr_begin(&w);
    vvs_json_obj_begin(&w);
    vvs_json_key(&w, "n");
    vvs_json_int(&w, 1);
    vvs_json_obj_end(&w);
    vvs_json_arr_end(&w);
    vvs_json_obj_end(&w);
    assert_int_equal(vvs_json_end(&w), VVS_OK);
    assert_string_equal(text(), "{\n  \"pose\": [ 1, 2.5 ],\n  \"v\": [\n    {\n      \"n\": 1\n"
                                "    }\n  ]\n}\n");
}

static void test_escapes(void **state)
{
    vvs_json_writer w;
    (void)state;
    start(&w, 0);
    vvs_json_arr_begin(&w);
    vvs_json_str(&w, "q\"b\\s/\n\r\t\b\f\x01\x7f");
    vvs_json_str(&w, "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"); /* valid UTF-8 kept */
    vvs_json_str(&w, "bad \xff \xc3 \xed\xa0\x80 \xc0\xaf");        /* invalid bytes replaced */
    vvs_json_arr_end(&w);
    assert_int_equal(vvs_json_end(&w), VVS_OK);
    assert_string_equal(text(), "[\"q\\\"b\\\\s/\\n\\r\\t\\b\\f\\u0001\\u007f\","
                                "\"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\","
                                "\"bad \\ufffd \\ufffd \\ufffd\\ufffd\\ufffd \\ufffd\\ufffd\"]\n");
}

typedef void (*misuse_fn)(vvs_json_writer *w);

static void value_without_key(vvs_json_writer *w)
{
    vvs_json_obj_begin(w);
    vvs_json_num(w, 1.0);
    vvs_json_obj_end(w);
}
static void key_in_array(vvs_json_writer *w)
{
    vvs_json_arr_begin(w);
    vvs_json_key(w, "k");
    vvs_json_arr_end(w);
}
static void unbalanced(vvs_json_writer *w)
{
    vvs_json_obj_begin(w);
    vvs_json_arr_end(w);
}
static void unfinished(vvs_json_writer *w)
{
    vvs_json_obj_begin(w);
    vvs_json_key(w, "k");
}
static void two_documents(vvs_json_writer *w)
{
    vvs_json_num(w, 1.0);
    vvs_json_num(w, 2.0);
}
static void key_twice(vvs_json_writer *w)
{
    vvs_json_obj_begin(w);
    vvs_json_key(w, "a");
    vvs_json_key(w, "b");
    vvs_json_num(w, 1.0);
    vvs_json_obj_end(w);
}
static void too_deep(vvs_json_writer *w)
{
    int i;
    for (i = 0; i <= VVS_JSON_MAX_DEPTH; i++)
        vvs_json_arr_begin(w);
    for (i = 0; i <= VVS_JSON_MAX_DEPTH; i++)
        vvs_json_arr_end(w);
}
static void nothing(vvs_json_writer *w)
{
    (void)w;
}

static void test_misuse(void **state)
{
    static const misuse_fn cases[] = {value_without_key, key_in_array, unbalanced, unfinished,
                                      two_documents,     key_twice,    too_deep,   nothing};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        vvs_json_writer w;
        start(&w, 0);
        cases[i](&w);
        if (vvs_json_end(&w) != VVS_ERR_INVALID) {
            print_error("misuse case %d accepted\n", (int)i);
            fail();
        }
        fclose(out);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_compact),
        cmocka_unit_test(test_pretty),
        cmocka_unit_test(test_escapes),
        cmocka_unit_test(test_misuse),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
