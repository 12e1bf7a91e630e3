// Made by tools/fixtures/make_noise_stream_fixtures.py; do not edit.

struct BitsCase {
  std::uint64_t seed, loop, repetition;
  std::uint64_t bits[8];
};
constexpr BitsCase kBitsCases[] = {
    {20240601ULL, 1, 0, {0xeb389f1ba5b51a79ULL, 0x7ca6722e51d8b91dULL, 0x7f0c61c9757f43cbULL, 0xbaa54c713d7d4a8eULL, 0x2dd57851fdaa0d4fULL, 0x1b255f34119eb718ULL, 0xd191b5effc4f698aULL, 0xb60a962b4b84735bULL}},
    {20240601ULL, 2, 0, {0x88cceb2dc4e9abd7ULL, 0x7d78d46981fd30b1ULL, 0xab407ae1d2c04ca9ULL, 0x66ea584933e27332ULL, 0x6d61c1fe690500b4ULL, 0x5ce40eaa470acf79ULL, 0x94cf49de97299b33ULL, 0xc7350aad5328ca68ULL}},
    {20240601ULL, 1, 1, {0xac4a64230e70c11fULL, 0x7c6aad13d94082c5ULL, 0xc7f25c2b809c6bcfULL, 0xdcf8c277d5d8dbd3ULL, 0xbbedb680d36e40b2ULL, 0x055f844448eb59a5ULL, 0xfdcd357454ae93cfULL, 0x5aa03902ac0e94fdULL}},
    {0ULL, 0, 0, {0xaffd58ce2831789bULL, 0x70ce1a8b93000580ULL, 0x4bb9bdbe68117924ULL, 0x23de6d32dbce8407ULL, 0x3d2e54f75aadd330ULL, 0xd5e8ae1a4c8ec4a1ULL, 0xd1e176efc9850ebfULL, 0x39c0ee34bfc6aceeULL}},
    {18446744073709551615ULL, 100000, 7, {0x49d68da8020202a6ULL, 0xb342becda6403e20ULL, 0x6ef840395698fe59ULL, 0x8a01087c3a498658ULL, 0x16aeb089895a55ccULL, 0x7ad7e4727b70800cULL, 0x8611d11fedc3a550ULL, 0x5dea85d0ad0ffb80ULL}},
};

constexpr std::uint64_t kNormalSeed = 20240601, kNormalLoop = 3, kNormalRepetition = 0;
constexpr int kNormalDraws = 100000;
struct NormalCase {
  int index;
  double value;
  const char* path;
};
constexpr NormalCase kNormalCases[] = {
    {0, -0x1.256390993409bp+0, "common"},
    {1, -0x1.237efab21a83cp+0, "common"},
    {2, -0x1.1b5bc334dc0ccp-2, "common"},
    {3, -0x1.109778da5c410p+1, "common"},
    {4, 0x1.51e50e13c9b67p-1, "common"},
    {5, 0x1.d3e2389fb3fb6p-1, "common"},
    {6, 0x1.6d47c32b099e8p-3, "common"},
    {7, -0x1.2dd498bc65a83p+0, "common"},
    {8, -0x1.c0141b6de10dcp-6, "common"},
    {9, 0x1.6440b5cae2f08p-1, "common"},
    {10, 0x1.b639fed0725f6p-1, "common"},
    {11, 0x1.2845f74816881p+0, "common"},
    {12, 0x1.7b446a9f61aaap-1, "common"},
    {13, 0x1.f198917bd27b6p-1, "common"},
    {14, 0x1.5cd37754954b3p-1, "common"},
    {15, -0x1.c9305e571184cp-2, "common"},
    {47, -0x1.3aed596407552p-5, "wedge"},
    {92, -0x1.8b82ac647f7fdp-4, "wedge"},
    {153, 0x1.f43666e64ea8cp-3, "again"},
    {230, -0x1.d325244306365p-4, "wedge"},
    {370, -0x1.8dc6adb308cb8p-3, "wedge"},
    {379, -0x1.3bd36a866deadp+0, "again"},
    {610, -0x1.4f6cde71f92cep-3, "again"},
    {728, 0x1.aabff186ca43dp-1, "again"},
    {5975, -0x1.ca92f13b6b54dp+1, "tail"},
    {6242, 0x1.df5c9fa9369a3p+1, "tail"},
    {7793, -0x1.dae7fd1299ed0p+1, "tail"},
    {8472, 0x1.cc4ebc44296a6p+1, "tail"},
};

// scipy.stats.chi2.ppf(1 - 1e-4, 65): 116.15990747800672
constexpr double kChiSquareCritical = 116.15990747800672;
