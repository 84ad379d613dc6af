# image: the PNG writer (own deflate or zlib) and reader.
ds_layer(image DEPENDS base SOURCES deflate.c png.c PRIVATE_LIBS PkgConfig::PNG PkgConfig::ZLIB)
