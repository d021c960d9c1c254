# PlatformIO pre-build script (platformio.ini, extra_scripts): the hash of the header the build
# compiles, ../generated/tvc_gains.h, as every other build computes it (docs/FORMATS.md, "The
# header's hash": the first 16 hex digits of the SHA-256 of the file's bytes), passed as
# TVC_GAINS_HASH for firmware/src/gains_tag.cpp.
import hashlib
import os

Import("env")  # noqa: F821 (SCons)

header = os.path.join(env.subst("$PROJECT_DIR"), "..", "generated", "tvc_gains.h")  # noqa: F821
with open(header, "rb") as f:
    digest = hashlib.sha256(f.read()).hexdigest()[:16]
env.Append(CPPDEFINES=[("TVC_GAINS_HASH", '\\"%s\\"' % digest)])  # noqa: F821
