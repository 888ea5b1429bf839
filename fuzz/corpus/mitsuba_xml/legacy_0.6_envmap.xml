<?xml version="1.0" encoding="utf-8"?>
<!-- Image-based lighting in Mitsuba 0.6 syntax: an envmap with its 0.6 options (scale, toWorld,
     gamma, cache), a mirror and a frosted glass sphere with Mitsuba 0.6's Ashikhmin–Shirley
     distribution, the photonmapper with its photon counts, a hammersley sampler. -->
<scene version="0.6.0">
	<integrator type="photonmapper">
		<integer name="maxDepth" value="6"/>
		<integer name="globalPhotons" value="250000"/>
		<integer name="causticPhotons" value="250000"/>
		<integer name="directSamples" value="16"/>
		<integer name="glossySamples" value="32"/>
		<integer name="lookupSize" value="120"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="toWorld">
			<lookat origin="0, 0.8, 4" target="0, 0.5, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="hammersley">
			<integer name="sampleCount" value="4"/>
			<integer name="scramble" value="-1"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<rfilter type="mitchell"/>
		</film>
	</sensor>

	<emitter type="envmap">
		<string name="filename" value="../../../reference/textures/rgb.hdr"/>
		<float name="scale" value="2"/>
		<float name="gamma" value="-1"/>
		<boolean name="cache" value="false"/>
		<float name="samplingWeight" value="1"/>
		<transform name="toWorld">
			<rotate y="1" angle="90"/>
		</transform>
	</emitter>

	<shape type="sphere">
		<point name="center" x="-0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="conductor">
			<string name="material" value="none"/>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="roughdielectric">
			<string name="distribution" value="as"/>
			<float name="alphaU" value="0.1"/>
			<float name="alphaV" value="0.3"/>
			<string name="intIOR" value="bk7"/>
			<string name="extIOR" value="air"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse"/>
	</shape>
</scene>
