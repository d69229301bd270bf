"""Hand-made sensor frames (through the canbus encoders) for core tests that run without the plant."""
from canbus.custom import encode_custom
from canbus.n2k import encode_pgn

GPS, RUDDER, RC, POWER, IMU = 5, 2, 3, 4, 6


def status(node, status=0, errors=0):
    return [encode_custom("NODE_STATUS", node_id=node, cpu_load=None, temperature=None, voltage=None,
                          status=status, errors=errors)]


def gps_fix(lat, lon, mode=2):
    return (encode_pgn(129539, {"sid": 0, "desiredMode": 2, "actualMode": mode, "hdop": 1.0, "vdop": 1.0,
                                "tdop": None}, GPS)
            + encode_pgn(129025, {"latitude": lat, "longitude": lon}, GPS))


def cog_sog(cog, sog):
    return encode_pgn(129026, {"sid": 0, "cogReference": 0, "cog": cog, "sog": sog}, GPS)


def imu(yaw=0.0, rate_z=0.0, pitch=0.0, roll=0.0):
    return [encode_custom("IMU_DATA", yaw=yaw, pitch=pitch, roll=roll),
            encode_custom("ANG_VEL_DATA", x_rate=0.0, y_rate=0.0, z_rate=rate_z)]


def water_speed(speed):
    return encode_pgn(128259, {"sid": 0, "speedWaterReferenced": speed, "speedGroundReferenced": None,
                               "speedWaterReferencedType": 0, "speedDirection": None}, GPS)


def rudder(angle=0.0, calibrated=True, errors=0):
    return (encode_pgn(127245, {"instance": None, "directionOrder": 0, "angleOrder": None, "position": angle}, RUDDER)
            + status(RUDDER, 0x1 if calibrated else 0, errors))


def prop(rpm=0.0, status_bits=0x4000):
    return [encode_custom("ACS300_HEARTBEAT", data_a=int(rpm), data_b=0, voltage=0, status=status_bits)]


def all_core(lat, lon, *, skip=(), speed=1.5, cog=0.0, yaw=0.0, rate_z=0.0):
    """One burst of every core subsystem's frames (those named in `skip` left out)."""
    frames = []
    if "gps" not in skip:
        frames += gps_fix(lat, lon) + cog_sog(cog, speed)
    if "imu" not in skip:
        frames += imu(yaw, rate_z)
    if "dst800" not in skip:
        frames += water_speed(speed)
    if "rudder" not in skip:
        frames += rudder()
    if "prop" not in skip:
        frames += prop(rpm=150.0)  # turning, as the boat is under way
    return frames
