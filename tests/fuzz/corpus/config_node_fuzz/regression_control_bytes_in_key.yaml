# teleop-tracker configuration (--config). Values shown are the built-in defaults.
source: synthetic        # synthetic: a scripted wrist circling, dead-man held 4 s / released 1 s; replay: replay_file
replay_f[Üile: ""          # replay: CSV stamp_ns,x,y,z,qw,qx,qy,qz,deadman (docs/arm.mrelease_every_s: 5.0   # the dead-man switch is released for 1 s in every this many s
