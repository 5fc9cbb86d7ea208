/* test_json.c - the JSON writer (examples/common/json.c): exact output,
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

#include "json.h"

static FILE *out;
static char buf[4096];

static void start(json_writer *w, int pretty)
{
    out = tmpfile();
    assert_non_null(out);
    json_init(w, out, pretty);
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
    json_writer w;
    (void)state;
    start(&w, 0);
    json_obj_begin(&w);
    json_key(&w, "a");
    json_num(&w, 0.1);
    json_key(&w, "b");
    json_arr_begin(&w);
    json_int(&w, -3);
    json_bool(&w, 1);
    json_null(&w);
    json_str(&w, NULL);
    json_num(&w, (double)NAN);
    json_num(&w, (double)INFINITY);
    json_arr_end(&w);
    json_key(&w, "c");
    json_obj_begin(&w);
    json_obj_end(&w);
    json_key(&w, "d");
    json_arr_begin(&w);
    json_arr_end(&w);
    json_obj_end(&w);
    assert_int_equal(json_end(&w), VVS_OK);
    assert_string_equal(text(),
                        "{\"a\":0.10000000000000001,\"b\":[-3,true,null,null,null,null],"
                        "\"c\":{},\"d\":[]}\n");
}

static void test_pretty(void **state)
{
    json_writer w;
    (void)state;
    start(&w, 1);
    json_obj_begin(&w);
    json_key(&w, "pose");
    json_arr_begin_flat(&w);
    json_num(&w, 1.0);
    json_num(&w, 2.5);
    json_arr_end(&w);
    json_key(&w, "v");
    json_arr_begin(&w);
    json_obj_begin(&w);
    json_key(&w, "n");
    json_int(&w, 1);
    json_obj_end(&w);
    json_arr_end(&w);
    json_obj_end(&w);
    assert_int_equal(json_end(&w), VVS_OK);
    assert_string_equal(text(), "{\n  \"pose\": [ 1, 2.5 ],\n  \"v\": [\n    {\n      \"n\": 1\n"
                                "    }\n  ]\n}\n");
}

static void test_escapes(void **state)
{
    json_writer w;
    (void)state;
    start(&w, 0);
    json_arr_begin(&w);
    json_str(&w, "q\"b\\s/\n\r\t\b\f\x01\x7f");
    json_str(&w, "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"); /* valid UTF-8 kept */
    json_str(&w, "bad \xff \xc3 \xed\xa0\x80 \xc0\xaf");        /* invalid bytes replaced */
    json_arr_end(&w);
    assert_int_equal(json_end(&w), VVS_OK);
    assert_string_equal(text(), "[\"q\\\"b\\\\s/\\n\\r\\t\\b\\f\\u0001\\u007f\","
                                "\"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\","
                                "\"bad \\ufffd \\ufffd \\ufffd\\ufffd\\ufffd \\ufffd\\ufffd\"]\n");
}

typedef void (*misuse_fn)(json_writer *w);

static void value_without_key(json_writer *w)
{
    json_obj_begin(w);
    json_num(w, 1.0);
    json_obj_end(w);
}
static void key_in_array(json_writer *w)
{
    json_arr_begin(w);
    json_key(w, "k");
    json_arr_end(w);
}
static void unbalanced(json_writer *w)
{
    json_obj_begin(w);
    json_arr_end(w);
}
static void unfinished(json_writer *w)
{
    json_obj_begin(w);
    json_key(w, "k");
}
static void two_documents(json_writer *w)
{
    json_num(w, 1.0);
    json_num(w, 2.0);
}
static void key_twice(json_writer *w)
{
    json_obj_begin(w);
    json_key(w, "a");
    json_key(w, "b");
    json_num(w, 1.0);
    json_obj_end(w);
}
static void too_deep(json_writer *w)
{
    int i;
    for (i = 0; i <= JSON_MAX_DEPTH; i++)
        json_arr_begin(w);
    for (i = 0; i <= JSON_MAX_DEPTH; i++)
        json_arr_end(w);
}
static void nothing(json_writer *w)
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
        json_writer w;
        start(&w, 0);
        cases[i](&w);
        if (json_end(&w) != VVS_ERR_INVALID) {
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
