# hil
