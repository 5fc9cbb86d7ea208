/* static_assert.h - private: compile-time checks in C99.
 * VVS__STATIC_ASSERT(cond, name) at file scope stops the build when the
 * integer constant expression cond is false (an array of size -1); name
 * says what is checked.  Used to tie the public workspace sizes (integer
 * constant expressions in the headers) to the types and layouts in src/. */
#ifndef VVS_STATIC_ASSERT_H
#define VVS_STATIC_ASSERT_H

#define VVS__STATIC_ASSERT(cond, name) typedef char vvs__static_assert_##name[(cond) ? 1 : -1]

#endif /* VVS_STATIC_ASSERT_H */
