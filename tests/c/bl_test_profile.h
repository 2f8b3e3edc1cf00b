/*
 * bl_test_profile.h -- for the C tests: read a profile shipped in data/profiles/ (the
 * reader's message on stderr when it fails; NULL then).  o may be NULL (reader defaults).
 */
#ifndef BL_TEST_PROFILE_H
#define BL_TEST_PROFILE_H

#include <stdio.h>

#include "contact_profile.h"

static inline bl_profile *bl_test_profile(bl_ctx *ctx, const char *name, const bl_profile_opts *o)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/data/profiles/%s", BL_SOURCE_DIR, name);
    bl_profile *p = NULL;
    if (bl_profile_read(ctx, path, o, &p)) fprintf(stderr, "%s\n", bl_ctx_message(ctx));
    return p;
}

#endif
