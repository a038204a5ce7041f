<library path="lib/libactive_yoke_nodelets">
</library>
