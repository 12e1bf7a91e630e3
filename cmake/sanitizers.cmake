# ASan + UBSan for every target when NCSMAC_SANITIZE is on (the test script's second build).
if(NCSMAC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
