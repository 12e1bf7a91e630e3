// Symbol visibility of the gnuradio-ncsmac library (GNU Radio's OOT convention).
#pragma once

#include <gnuradio/attributes.h>

#ifdef gnuradio_ncsmac_EXPORTS
#define NCSMAC_API __GR_ATTR_EXPORT
#else
#define NCSMAC_API __GR_ATTR_IMPORT
#endif
