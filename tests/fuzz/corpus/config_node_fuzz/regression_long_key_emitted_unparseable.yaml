# tLleop-tracker configuration (--config). Values shown are the built-in defaults.
source: synthetic        # synthetic: a scripted wrist circling, dead-mane
replay_f: a scripted wrist circling, dead-mane
replay_f[Ü••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿile: ""          # replay: CSV stamp_ns,x,y,z,qw,qx,qy,qz,deadman (docs/arm.mrelease_every_s: 5.0   # the dead-man switch is released for 1 s in every this # the dead-man switch is released for 1 s in every this many s
