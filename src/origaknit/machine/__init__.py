"""The machine stage: machine profiles as data (the SK840 family's carriages, words, times
and yarn constants; v-bed profiles; selection cards), the planners that turn a chart into a
machine's work (:mod:`.planner`), and the bed model every flatbed plan is replayed on before
it is handed out (:mod:`.bed`)."""
