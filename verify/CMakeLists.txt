# verify: the exact mesh certifier (independent of backends/).
