"""A ROS node in its own rclpy context and domain that records what it hears: the other side of the
solver for tests, benchmarks and scripts (subscribe, publish, call services)."""
import threading
import time

from .. import ros_env

ros_env.apply_defaults()

import rclpy  # noqa: E402
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor  # noqa: E402
from rclpy.signals import SignalHandlerOptions  # noqa: E402

from .ros_types import RELIABLE, message_class, qos_for  # noqa: E402


class Listener:
    def __init__(self, domain_id, name="sph_listener"):
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id, signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node(name, context=self.context)
        self.lock = threading.Lock()
        self.heard = {}  # topic -> [(wall time, CDR bytes)]
        self._executor = SingleThreadedExecutor(context=self.context)
        self._executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self):
        try:
            self._executor.spin()
        except ExternalShutdownException:
            pass

    def subscribe(self, topic, type_name):
        """Record every message on `topic` (CDR bytes), with the QoS the solver offers it."""
        self.heard.setdefault(topic, [])

        def on(data):
            with self.lock:
                self.heard[topic].append((time.perf_counter(), data))

        self.node.create_subscription(message_class(type_name), topic, on, qos_for(topic), raw=True)

    def messages(self, topic):
        with self.lock:
            return [d for _, d in self.heard.get(topic, [])]

    def publisher(self, topic, type_name):
        return self.node.create_publisher(message_class(type_name), topic, RELIABLE)

    def topic_types(self):
        """{topic: [types]} of the graph as this node sees it."""
        return {name: types for name, types in self.node.get_topic_names_and_types()}

    def wait_until(self, condition, timeout, what="condition"):
        end = time.perf_counter() + timeout
        while time.perf_counter() < end:
            if condition():
                return
            time.sleep(0.05)
        raise TimeoutError(f"{what} not met within {timeout:g} s")

    def call(self, service, timeout=20.0):
        """Call a std_srvs/Trigger service; returns (success, message)."""
        from std_srvs.srv import Trigger

        client = self.node.create_client(Trigger, service)
        try:
            if not client.wait_for_service(timeout_sec=timeout):
                raise TimeoutError(f"service {service} not available within {timeout:g} s")
            future = client.call_async(Trigger.Request())
            self.wait_until(future.done, timeout, f"an answer from {service}")
            r = future.result()
            return r.success, r.message
        finally:
            self.node.destroy_client(client)

    def close(self):
        self._executor.shutdown(timeout_sec=2.0)
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)
        self._thread.join(timeout=2.0)
